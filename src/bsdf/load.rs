//! Reading a BSDF file into a [`Bsdf`] (bsdf.c's `SDloadFile`, bsdf_m.c's
//! `SDloadMtx`), and the process-wide cache Radiance's `loadBSDF` keeps:
//! each file is found on RAYPATH and read once, however many materials
//! name it.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use roxmltree::{Document, Node};

use crate::bsdf::klems::KlemsMatrix;
use crate::bsdf::klems_basis::{builtin, AngleBasis, Orient};
use crate::bsdf::xml::{self, child, child_text, children, XmlError};
use crate::bsdf::{Bsdf, Component, Distribution};
use crate::error::{warning, Error, Result};

/// A failed load: the error and, when it is the file's fault, its line.
fn fail(line: u32, message: impl Into<String>) -> XmlError {
    XmlError { line, message: message.into() }
}

/// Units of the `Material` dimensions, in metres (`to_meters`).
fn to_meters(unit: Option<&str>) -> Option<f64> {
    let Some(u) = unit else { return Some(1.0) };
    match u.to_ascii_lowercase().as_str() {
        "meter" => Some(1.0),
        "foot" => Some(0.3048),
        "inch" => Some(0.0254),
        "centimeter" => Some(0.01),
        "millimeter" => Some(0.001),
        _ => None,
    }
}

/// The checks `SDloadGeometry` makes (the dimensions and geometry are not
/// used in rendering).
fn check_geometry(doc: &Document, layer: Node) -> std::result::Result<(), XmlError> {
    if let Some(mat) = child(layer, "Material") {
        for dim in ["Width", "Height", "Thickness"] {
            if let Some(n) = child(mat, dim) {
                let unit = n.attribute("unit");
                let Some(f) = to_meters(unit) else {
                    return Err(XmlError::at(doc, n, format!("Unknown dimensional unit '{}'", unit.unwrap_or(""))));
                };
                if xml::atof(&xml::text(n)) * f < 0.0 {
                    return Err(XmlError::at(doc, n, "Negative dimension"));
                }
            }
        }
    }
    if let Some(g) = child(layer, "Geometry")
        && let Some(fmt) = g.attribute("format")
        && !fmt.eq_ignore_ascii_case("MGF")
    {
        return Err(XmlError::at(doc, g, format!("Unrecognized geometry format '{fmt}'")));
    }
    Ok(())
}

/// Parse the text of a BSDF file named `name`.
pub fn parse_bsdf(name: &str, text: &str) -> std::result::Result<Bsdf, XmlError> {
    let doc = xml::parse(text)?;
    let root = doc.root_element();
    if root.tag_name().name() != "WindowElement" {
        return Err(XmlError::at(&doc, root, "top level node not 'WindowElement'"));
    }
    if let Some(ft) = child(root, "FileType")
        && xml::text(ft) != "BSDF"
    {
        return Err(XmlError::at(&doc, ft, "wrong FileType (must be 'BSDF')"));
    }
    let Some(layer) = child(root, "Optical").and_then(|o| child(o, "Layer")) else {
        return Err(XmlError::at(&doc, root, "no optical layers"));
    };
    check_geometry(&doc, layer)?;
    let def = child(layer, "DataDefinition");
    let structure = def.map(|d| child_text(d, "IncidentDataStructure")).unwrap_or_default();
    let at = |n: Option<Node>| n.map(|n| xml::line_of(&doc, n)).unwrap_or_else(|| xml::line_of(&doc, layer));
    if structure.is_empty() {
        return Err(fail(at(def), "missing IncidentDataStructure"));
    }
    let mut sd = Bsdf { name: name.to_string(), ..Bsdf::default() };
    if structure.eq_ignore_ascii_case("TensorTree3") || structure.eq_ignore_ascii_case("TensorTree4") {
        let ndim = if structure.eq_ignore_ascii_case("TensorTree3") { 3 } else { 4 };
        for block in visible_blocks(&doc, layer, ["CIE-u", "CIE-v"])? {
            read_tree_block(&doc, block, ndim, &mut sd)?;
        }
        finish(&mut sd);
        return Ok(sd);
    }
    let rows_incident = if structure.eq_ignore_ascii_case("Rows") {
        true
    } else if structure.eq_ignore_ascii_case("Columns") {
        false
    } else {
        return Err(fail(at(def), format!("unsupported IncidentDataStructure '{structure}'")));
    };
    let mut bases = builtin();
    if let Some(d) = def {
        for ab in children(d, "AngleBasis") {
            read_angle_basis(&doc, ab, &mut bases)?;
        }
    }
    for block in visible_blocks(&doc, layer, ["CIE-X", "CIE-Z"])? {
        read_block(&doc, block, &bases, rows_incident, &mut sd)?;
    }
    finish(&mut sd);
    Ok(sd)
}

/// The data blocks of the layer's visible (CIE Y) data, in order; other
/// spectra are skipped as Radiance skips them, except the colour channels
/// `colour` of this kind of data, which are refused (not built).
fn visible_blocks<'a, 'i>(doc: &Document, layer: Node<'a, 'i>, colour: [&str; 2]) -> std::result::Result<Vec<Node<'a, 'i>>, XmlError> {
    let mut blocks = Vec::new();
    for wd in children(layer, "WavelengthData") {
        let wl = child_text(wd, "Wavelength");
        if colour.iter().any(|c| wl.eq_ignore_ascii_case(c)) {
            return Err(XmlError::at(doc, wd, format!("colour BSDF data (Wavelength {wl}) is not built yet")));
        }
        if wl.eq_ignore_ascii_case("Visible") {
            blocks.extend(children(wd, "WavelengthDataBlock"));
        }
    }
    Ok(blocks)
}

/// Separate the diffuse parts and drop what is left of insignificant
/// distributions.
fn finish(sd: &mut Bsdf) {
    // Radiance quantises incident tree coordinates by one static step, the
    // smallest cell of the trees read so far: here, of this file's trees.
    let mut quantum = 1.0f64 / 256.0;
    for df in [&sd.rf, &sd.rb, &sd.tf, &sd.tb].into_iter().flatten() {
        for c in &df.comps {
            if let Component::Tree(t) = c {
                quantum = quantum.min(t.quantum());
            }
        }
    }
    for df in [&mut sd.rf, &mut sd.rb, &mut sd.tf, &mut sd.tb].into_iter().flatten() {
        for c in &mut df.comps {
            if let Component::Tree(t) = c {
                t.set_quantum(quantum);
            }
        }
    }
    sd.r_lamb_front = take_diffuse(&mut sd.rf);
    sd.r_lamb_back = take_diffuse(&mut sd.rb);
    sd.t_lamb_front = take_diffuse(&mut sd.tf);
    if sd.tb.is_some() {
        sd.t_lamb_back = take_diffuse(&mut sd.tb);
        if sd.tf.is_none() {
            sd.t_lamb_front = sd.t_lamb_back;
        }
    } else if sd.tf.is_some() {
        sd.t_lamb_back = sd.t_lamb_front;
    }
    for df in [&mut sd.rf, &mut sd.rb, &mut sd.tf, &mut sd.tb] {
        if df.as_ref().is_some_and(|d| d.max_hemi <= 0.001) {
            *df = None;
        }
    }
}

/// One `WavelengthDataBlock` of a tensor tree (bsdf_t.c's `load_bsdf_data`).
fn read_tree_block(doc: &Document, block: Node, ndim: usize, sd: &mut Bsdf) -> std::result::Result<(), XmlError> {
    use crate::bsdf::tensor_tree::{Side, TensorTree};
    let dir = child_text(block, "WavelengthDataDirection");
    let (slot, side) = match dir.to_ascii_lowercase().as_str() {
        "transmission front" => (&mut sd.tb, Side::BackTransmission),
        "transmission back" => (&mut sd.tf, Side::FrontTransmission),
        "reflection front" => (&mut sd.rb, Side::BackReflection),
        "reflection back" => (&mut sd.rf, Side::FrontReflection),
        _ => return Ok(()),
    };
    let basis = child_text(block, "AngleBasis");
    if basis.is_empty() {
        return Err(XmlError::at(doc, block, "Missing angle basis"));
    }
    if !basis.eq_ignore_ascii_case("LBNL/Shirley-Chiu") {
        return Err(XmlError::at(doc, block, format!("Unsupported angle basis '{basis}'")));
    }
    let data = child(block, "ScatteringData");
    let text = data.map(xml::text).unwrap_or_default();
    let mut t = TensorTree::parse(&text, ndim, side).map_err(|m| XmlError::at(doc, data.unwrap_or(block), m))?;
    let (min_proj_sa, max_hemi) = t.extrema();
    *slot = Some(Distribution { comps: vec![Component::Tree(t)], min_proj_sa, max_hemi });
    Ok(())
}

/// A file's own angle basis (`load_angle_basis`); a name already known is
/// taken to be the same basis.
fn read_angle_basis(doc: &Document, ab: Node, bases: &mut Vec<AngleBasis>) -> std::result::Result<(), XmlError> {
    let name = child_text(ab, "AngleBasisName");
    if name.is_empty() || bases.iter().any(|b| b.name.eq_ignore_ascii_case(&name)) {
        return Ok(());
    }
    let mut rings = Vec::new();
    let mut lower = 0.0;
    for (k, block) in children(ab, "AngleBasisBlock").enumerate() {
        let bounds = child(block, "ThetaBounds");
        let bound = |what: &str| bounds.map(|b| xml::atof(&child_text(b, what))).unwrap_or(0.0);
        let upper = bound("UpperTheta");
        if k > 0 {
            let lt = bound("LowerTheta");
            let same = if lower != 0.0 { (lt / lower - 1.0).abs() <= 1e-6 } else { lt.abs() <= 1e-6 };
            if !same {
                return Err(XmlError::at(doc, block, format!("Theta values disagree in '{name}'")));
            }
        }
        let nphis = xml::atoi(&child_text(block, "nPhis"));
        if nphis <= 0 || (nphis == 1 && lower > crate::FTINY) || nphis > 1 << 20 {
            return Err(XmlError::at(doc, block, format!("Illegal phi count in '{name}'")));
        }
        rings.push((upper, nphis as usize));
        lower = upper;
    }
    if rings.is_empty() {
        return Err(XmlError::at(doc, ab, format!("no AngleBasisBlock in '{name}'")));
    }
    bases.push(AngleBasis::from_rings(&name, &rings));
    Ok(())
}

/// One `WavelengthDataBlock` of visible data (`load_bsdf_data`). Front and
/// back are WINDOW's, the reverse of Radiance's: "Transmission Front" is
/// light arriving at the back.
fn read_block(doc: &Document, block: Node, bases: &[AngleBasis], rows_incident: bool, sd: &mut Bsdf) -> std::result::Result<(), XmlError> {
    let dir = child_text(block, "WavelengthDataDirection");
    let (slot, inc_orient, out_orient) = match dir.to_ascii_lowercase().as_str() {
        "transmission front" => (&mut sd.tb, Orient::BackIn, Orient::FrontOut),
        "transmission back" => (&mut sd.tf, Orient::FrontIn, Orient::BackOut),
        "reflection front" => (&mut sd.rb, Orient::BackIn, Orient::BackOut),
        "reflection back" => (&mut sd.rf, Orient::FrontIn, Orient::FrontOut),
        // Radiance skips a block it cannot place.
        _ => return Ok(()),
    };
    let basis = |what: &str| -> std::result::Result<AngleBasis, XmlError> {
        let name = child_text(block, what);
        if name.is_empty() {
            return Err(XmlError::at(doc, block, format!("Missing {what}")));
        }
        bases
            .iter()
            .find(|b| b.name.eq_ignore_ascii_case(&name))
            .cloned()
            .ok_or_else(|| XmlError::at(doc, block, format!("Undefined {what} '{name}'")))
    };
    let inc = basis("ColumnAngleBasis")?;
    let out = basis("RowAngleBasis")?;
    let data = child(block, "ScatteringData");
    let text = data.map(xml::text).unwrap_or_default();
    if text.is_empty() {
        return Err(XmlError::at(doc, data.unwrap_or(block), "Missing BSDF ScatteringData"));
    }
    // Each value takes a character at least: a basis too big for the text
    // is refused before its matrix is made.
    let n = inc.nangles.checked_mul(out.nangles).filter(|&n| n <= text.len());
    let Some(vals) = n.and_then(|n| xml::numbers(&text, n)) else {
        let want = inc.nangles.saturating_mul(out.nangles);
        return Err(XmlError::at(doc, data.unwrap_or(block), format!("Bad/missing BSDF ScatteringData (want {want} numbers)")));
    };
    let mut m = KlemsMatrix::new(inc, inc_orient, out, out_orient);
    for (k, v) in vals.into_iter().enumerate() {
        let v = if v < 0.0 { 0.0 } else { v } as f32;
        if rows_incident {
            let (r, c) = (k / m.nout, k % m.nout);
            m.values[c * m.ninc + r] = v;
        } else {
            m.values[k] = v;
        }
    }
    let (min_proj_sa, max_hemi) = m.extrema();
    *slot = Some(Distribution { comps: vec![Component::Klems(m)], min_proj_sa, max_hemi });
    Ok(())
}

/// Separate the diffuse part of a distribution (`extract_diffuse`):
/// its hemispherical amount, taken from the components.
fn take_diffuse(df: &mut Option<Distribution>) -> f64 {
    let Some(d) = df.as_mut() else { return 0.0 };
    let mut diffuse = 0.0;
    for c in &mut d.comps {
        match c {
            Component::Klems(m) => {
                diffuse = m.subtract_min();
                m.finish();
            }
            Component::Tree(t) => diffuse = t.subtract_min(),
        }
    }
    d.max_hemi -= diffuse;
    diffuse
}

/// Read a BSDF file (the path found) named `name` by its material.
pub fn load_file(name: &str, path: &str) -> Result<Bsdf> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(&format!("cannot open BSDF \"{path}\""), &e))?;
    let text = String::from_utf8_lossy(&bytes);
    let sd = parse_bsdf(name, &text).map_err(|e| Error::user(format!("{path}:{}: {}", e.line, e.message)))?;
    let check = |amt: f64, df: &Option<Distribution>, what: &str| {
        let a = amt + df.as_ref().map_or(0.0, |d| d.max_hemi);
        if a > 1.01 {
            warning(format!("BSDF \"{name}\" has {:.1}% {what}", a * 100.0));
        }
    };
    check(sd.r_lamb_front, &sd.rf, "front reflection");
    check(sd.r_lamb_back, &sd.rb, "rear reflection");
    check(sd.t_lamb_front, &sd.tf, "front transmission");
    check(sd.t_lamb_back, &sd.tb, "back transmission");
    Ok(sd)
}

type Cache = Mutex<HashMap<String, Arc<Bsdf>>>;

fn cache() -> &'static Cache {
    static CACHE: OnceLock<Cache> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The BSDF a material names, found through RAYPATH (`getpath`) and read
/// on first use; later materials naming it share it.
pub fn load_cached(name: &str) -> Result<Arc<Bsdf>> {
    let mut map = cache().lock().unwrap_or_else(|p| p.into_inner());
    if let Some(sd) = map.get(name) {
        return Ok(sd.clone());
    }
    let Some(path) = crate::cal::getpath(name, &crate::cal::raypath()) else {
        return Err(Error::system(format!("cannot find BSDF file \"{name}\"")));
    };
    let sd = Arc::new(load_file(name, &path)?);
    map.insert(name.to_string(), sd.clone());
    Ok(sd)
}

/// How many files the cache holds (for tests of reading once).
pub fn cached_count() -> usize {
    cache().lock().unwrap_or_else(|p| p.into_inner()).len()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file with one block of `data` in a two-ring basis of its own (1 + 2
    /// patches), incident data in `structure`.
    fn file(structure: &str, wavelength: &str, direction: &str, data: &str) -> String {
        format!(
            "<?xml version='1.0'?><WindowElement xmlns='http://windows.lbl.gov'><FileType>BSDF</FileType><Optical><Layer>\
             <DataDefinition><IncidentDataStructure>{structure}</IncidentDataStructure><AngleBasis>\
             <AngleBasisName>Mine</AngleBasisName>\
             <AngleBasisBlock><nPhis>1</nPhis><ThetaBounds><LowerTheta>0</LowerTheta><UpperTheta>30</UpperTheta></ThetaBounds></AngleBasisBlock>\
             <AngleBasisBlock><nPhis>2</nPhis><ThetaBounds><LowerTheta>30</LowerTheta><UpperTheta>90</UpperTheta></ThetaBounds></AngleBasisBlock>\
             </AngleBasis></DataDefinition>\
             <WavelengthData><Wavelength>{wavelength}</Wavelength><WavelengthDataBlock>\
             <WavelengthDataDirection>{direction}</WavelengthDataDirection>\
             <ColumnAngleBasis>Mine</ColumnAngleBasis><RowAngleBasis>Mine</RowAngleBasis>\
             <ScatteringData>{data}</ScatteringData></WavelengthDataBlock></WavelengthData></Layer></Optical></WindowElement>"
        )
    }

    #[test]
    fn own_basis_rows_and_columns() {
        // Values 0.1 .. 0.9; the least (0.1, above 0.01/π) becomes diffuse.
        let data = "0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9";
        let rows = parse_bsdf("t", &file("Rows", "Visible", "Transmission Back", data)).unwrap();
        let cols = parse_bsdf("t", &file("Columns", "Visible", "Transmission Back", data)).unwrap();
        let (Some(r), Some(c)) = (rows.tf.as_ref(), cols.tf.as_ref()) else { panic!("no front transmission") };
        let (Component::Klems(r), Component::Klems(c)) = (&r.comps[0], &c.comps[0]) else { panic!() };
        assert_eq!(r.ninc, 3);
        // Rows: a row is one incident patch; Columns: a row is one exiting patch.
        assert_eq!(r.value(1, 0), c.value(0, 1));
        assert!((rows.t_lamb_front - std::f64::consts::PI * 0.1).abs() < 1e-3);
        assert_eq!(rows.t_lamb_back, rows.t_lamb_front);
        assert!(rows.rf.is_none() && rows.tb.is_none());
    }

    #[test]
    fn unknown_directions_are_skipped_and_colour_refused() {
        let data = "0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9";
        let sd = parse_bsdf("t", &file("Columns", "Visible", "Sideways", data)).unwrap();
        assert!(sd.rf.is_none() && sd.rb.is_none() && sd.tf.is_none() && sd.tb.is_none());
        let e = parse_bsdf("t", &file("Columns", "CIE-X", "Transmission Back", data)).unwrap_err();
        assert!(e.message.contains("not built yet"), "{e:?}");
        let e = parse_bsdf("t", &file("Diagonal", "Visible", "Transmission Back", data)).unwrap_err();
        assert!(e.message.contains("unsupported IncidentDataStructure"), "{e:?}");
        let e = parse_bsdf("t", &file("Columns", "Visible", "Transmission Back", "0.1 0.2")).unwrap_err();
        assert!(e.message.contains("ScatteringData"), "{e:?}");
    }

    #[test]
    fn theta_bounds_must_join() {
        let text = file("Columns", "Visible", "Transmission Back", "1 1 1 1 1 1 1 1 1").replace("<LowerTheta>30</LowerTheta>", "<LowerTheta>31</LowerTheta>");
        let e = parse_bsdf("t", &text).unwrap_err();
        assert!(e.message.contains("Theta values disagree"), "{e:?}");
    }

    #[test]
    fn tensor_tree_files_load() {
        let text = "<WindowElement><Optical><Layer><DataDefinition><IncidentDataStructure>TensorTree3</IncidentDataStructure></DataDefinition>\
            <WavelengthData><Wavelength>Visible</Wavelength><WavelengthDataBlock><WavelengthDataDirection>Reflection Back</WavelengthDataDirection>\
            <AngleBasis>LBNL/Shirley-Chiu</AngleBasis><ScatteringData>{ {0.2} {0.2} {0.2} {0.2} {0.5} {0.5} {0.5} {0.5} }</ScatteringData>\
            </WavelengthDataBlock></WavelengthData></Layer></Optical></WindowElement>";
        let sd = parse_bsdf("t", text).unwrap();
        // The used half (incident position below ½) is all 0.2: diffuse.
        assert!((sd.r_lamb_front - 0.2 * std::f64::consts::PI).abs() < 1e-6);
        let bad = text.replace("LBNL/Shirley-Chiu", "LBNL/Klems Full");
        assert!(parse_bsdf("t", &bad).unwrap_err().message.contains("Unsupported angle basis"));
        let colour = text.replace("<Wavelength>Visible", "<Wavelength>CIE-u");
        assert!(parse_bsdf("t", &colour).unwrap_err().message.contains("not built yet"));
    }
}
