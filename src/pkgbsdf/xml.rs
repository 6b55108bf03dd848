//! What pkgBSDF reads of a BSDF XML file (Radiance's `SDloadFile` up to
//! what the package needs): the material's name, maker and dimensions in
//! metres, the MGF geometry (scaled to metres by an `xf -s` when given in
//! other units), and whether a back-side reflection distribution remains
//! once its Lambertian part is taken out (LBNL/Klems matrices).

use roxmltree::Node;

/// The BSDF library's error classes, with its words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SdKind {
    File,
    Format,
    Argument,
    Data,
    Support,
}

impl SdKind {
    fn words(self) -> &'static str {
        match self {
            SdKind::File => "File input/output error",
            SdKind::Format => "File format error",
            SdKind::Argument => "Illegal argument",
            SdKind::Data => "Invalid data",
            SdKind::Support => "Unsupported feature",
        }
    }
}

/// A load failure, reported as `SDreportError` does.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SdError {
    pub kind: SdKind,
    pub detail: String,
}

impl SdError {
    fn new(kind: SdKind, detail: impl Into<String>) -> SdError {
        SdError { kind, detail: detail.into() }
    }

    /// The line `SDreportError` prints.
    pub fn report(&self) -> String {
        if self.detail.is_empty() { format!("{}\n", self.kind.words()) } else { format!("{}: {}\n", self.kind.words(), self.detail) }
    }
}

/// Longest name the library keeps (with its terminating NUL).
pub const NAME_LEN: usize = 128;

/// What pkgBSDF needs of a BSDF file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bsdf {
    pub name: String,
    pub material: String,
    pub maker: String,
    /// Width, height, thickness in metres.
    pub dim: [f64; 3],
    pub mgf: Option<String>,
    /// A back reflection distribution beyond its Lambertian part.
    pub back_reflection: bool,
}

/// The BSDF name of a file: its last path part without the suffix, as
/// `SDclipName` cuts it.
pub fn clip_name(fname: &str) -> String {
    let b = fname.as_bytes();
    let mut dot = None;
    for (k, &c) in b.iter().enumerate() {
        if c == b'.' {
            dot = Some(k);
        } else if c == b'/' {
            dot = None;
        }
    }
    let end = match dot {
        Some(d) if d >= 2 => d,
        _ => b.len(),
    };
    let start = if end >= NAME_LEN { end - NAME_LEN + 1 } else { 0 };
    String::from_utf8_lossy(&b[start..end]).into_owned()
}

fn child<'a, 'i>(n: Option<Node<'a, 'i>>, name: &str) -> Option<Node<'a, 'i>> {
    n?.children().find(|c| c.is_element() && c.tag_name().name() == name)
}

/// The element and its later siblings of the same name (ezxml's `next`).
fn same_named<'a, 'i>(first: Option<Node<'a, 'i>>) -> Vec<Node<'a, 'i>> {
    let Some(f) = first else { return Vec::new() };
    let name = f.tag_name().name();
    let mut v = vec![f];
    v.extend(f.next_siblings().skip(1).filter(|s| s.is_element() && s.tag_name().name() == name));
    v
}

/// The character data directly inside an element ("" when absent).
fn text(n: Option<Node>) -> String {
    n.map(|n| n.children().filter(|c| c.is_text()).filter_map(|c| c.text()).collect()).unwrap_or_default()
}

fn atof(s: &str) -> f64 {
    crate::io::octree::atof(s.trim_start())
}

/// Metres per unit; Err with the library's detail for an unknown unit.
fn to_meters(unit: Option<&str>) -> Result<f64, String> {
    let Some(u) = unit else { return Ok(1.0) };
    match u.to_ascii_lowercase().as_str() {
        "meter" => Ok(1.0),
        "foot" => Ok(0.3048),
        "inch" => Ok(0.0254),
        "centimeter" => Ok(0.01),
        "millimeter" => Ok(0.001),
        _ => Err(format!("Unknown dimensional unit '{u}'")),
    }
}

/// A name cut to the library's length, marked with "..." when cut.
fn clip_text(s: &str) -> String {
    let b = s.as_bytes();
    if b.len() < NAME_LEN {
        return s.to_string();
    }
    format!("{}...", String::from_utf8_lossy(&b[..NAME_LEN - 4]))
}

/// The text of a BSDF file, as `SDloadFile` fails to open it.
fn read_text(path: &str) -> Result<String, SdError> {
    let data = std::fs::read(path).map_err(|_| SdError::new(SdKind::File, format!("Cannot open BSDF \"{path}\"")))?;
    Ok(String::from_utf8_lossy(&data).into_owned())
}

fn parse_doc<'i>(text: &'i str, path: &str) -> Result<roxmltree::Document<'i>, SdError> {
    roxmltree::Document::parse(text).map_err(|e| SdError::new(SdKind::Format, format!("BSDF \"{path}\" {e}")))
}

/// Read the parts of `path` pkgBSDF uses; `name` is the BSDF's name.
pub fn load(path: &str, name: &str) -> Result<Bsdf, SdError> {
    let text = read_text(path)?;
    let doc = parse_doc(&text, path)?;
    let (mut b, layer) = header(&doc, name)?;
    if b.mgf.is_some() {
        b.back_reflection = back_reflection(layer, name)?;
    }
    Ok(b)
}

/// The header of `path` (`SDloadFile`'s checks and `SDloadGeometry`):
/// material name, maker, dimensions and geometry, without the
/// distributions (`back_reflection` is left false).
pub fn load_header(path: &str, name: &str) -> Result<Bsdf, SdError> {
    let text = read_text(path)?;
    let doc = parse_doc(&text, path)?;
    header(&doc, name).map(|(b, _)| b)
}

/// The header of a parsed file and its first optical layer.
fn header<'a, 'i>(doc: &'a roxmltree::Document<'i>, name: &str) -> Result<(Bsdf, Node<'a, 'i>), SdError> {
    let root = doc.root_element();
    if root.tag_name().name() != "WindowElement" {
        return Err(SdError::new(SdKind::Format, format!("BSDF \"{name}\": top level node not 'WindowElement'")));
    }
    let ft = child(Some(root), "FileType");
    if ft.is_some() && text(ft) != "BSDF" {
        return Err(SdError::new(SdKind::Format, format!("XML \"{name}\": wrong FileType (must be 'BSDF')")));
    }
    let layer = child(child(Some(root), "Optical"), "Layer")
        .ok_or_else(|| SdError::new(SdKind::Format, format!("BSDF \"{name}\": no optical layers")))?;
    let mut b = Bsdf { name: name.to_string(), ..Bsdf::default() };
    let mut detail = String::new();
    if let Some(mat) = child(Some(layer), "Material") {
        if let Some(n) = child(Some(mat), "Name") {
            b.material = clip_text(&text(Some(n)));
        }
        if let Some(n) = child(Some(mat), "Manufacturer") {
            b.maker = clip_text(&text(Some(n)));
        }
        for (k, tag) in ["Width", "Height", "Thickness"].iter().enumerate() {
            if let Some(n) = child(Some(mat), tag) {
                let f = to_meters(n.attribute("unit")).unwrap_or_else(|d| {
                    if detail.is_empty() {
                        detail = d;
                    }
                    -1.0
                });
                b.dim[k] = atof(&text(Some(n))) * f;
            }
        }
        if b.dim.iter().any(|&d| d < 0.0) {
            if detail.is_empty() {
                detail = format!("Negative dimension in \"{name}\"");
            }
            return Err(SdError::new(SdKind::Data, detail));
        }
    }
    if let Some(geom) = child(Some(layer), "Geometry") {
        if let Some(fmt) = geom.attribute("format")
            && !fmt.eq_ignore_ascii_case("MGF")
        {
            return Err(SdError::new(SdKind::Support, format!("Unrecognized geometry format '{fmt}' in \"{name}\"")));
        }
        if let Some(block) = child(Some(geom), "MGFblock") {
            let mgf = text(Some(block));
            let mgf = mgf.trim_start_matches([' ', '\t', '\n', '\r', '\x0b', '\x0c']);
            if !mgf.is_empty() {
                let f = to_meters(block.attribute("unit")).map_err(|d| SdError::new(SdKind::Format, d))?;
                b.mgf = Some(if !(0.99..=1.01).contains(&f) {
                    format!("xf -s {}\n{mgf}\nxf\n", crate::io::cformat::format_f(f, 5))
                } else {
                    mgf.to_string()
                });
            }
        }
    }
    Ok((b, layer))
}

/// The built-in angle bases: name, and per latitude (lower theta, phis),
/// closed by (90, 0).
const BASES: [(&str, &[(f64, usize)]); 3] = [
    (
        "LBNL/Klems Full",
        &[(0., 1), (5., 8), (15., 16), (25., 20), (35., 24), (45., 24), (55., 24), (65., 16), (75., 12), (90., 0)],
    ),
    ("LBNL/Klems Half", &[(0., 1), (6.5, 8), (19.5, 12), (32.5, 16), (45.5, 20), (58.5, 12), (71.5, 8), (90., 0)]),
    ("LBNL/Klems Quarter", &[(0., 1), (9., 8), (27., 12), (45., 12), (63., 8), (90., 0)]),
];

/// Projected solid angle of each patch of a basis.
fn patch_psa(lats: &[(f64, usize)]) -> Vec<f64> {
    let mut out = Vec::new();
    for w in lats.windows(2) {
        let (t0, t1) = (w[0].0.to_radians(), w[1].0.to_radians());
        let ohm = std::f64::consts::PI * (t0.cos().powi(2) - t1.cos().powi(2)) / w[0].1 as f64;
        out.extend(std::iter::repeat_n(ohm, w[0].1));
    }
    out
}

/// Does the layer's back reflection ("Reflection Front" in WINDOW's
/// orientation) keep more than 0.1% hemispherical reflection once its
/// least value, the Lambertian part, is taken out?
fn back_reflection(layer: Node, name: &str) -> Result<bool, SdError> {
    let def = child(Some(layer), "DataDefinition");
    let structure = text(child(def, "IncidentDataStructure"));
    let rows = match structure.to_ascii_lowercase().as_str() {
        "rows" => true,
        "columns" => false,
        "" => return Err(SdError::new(SdKind::Format, format!("BSDF \"{name}\": missing IncidentDataStructure"))),
        _ => {
            return Err(SdError::new(
                SdKind::Support,
                format!("BSDF \"{name}\": tensor-tree data is not read by this pkgBSDF"),
            ))
        }
    };
    let mut bases: Vec<(String, Vec<(f64, usize)>)> =
        BASES.iter().map(|(n, l)| (n.to_string(), l.to_vec())).collect();
    for ab in same_named(child(def, "AngleBasis")) {
        let bname = text(child(Some(ab), "AngleBasisName"));
        if bname.is_empty() || bases.iter().any(|(n, _)| n.eq_ignore_ascii_case(&bname)) {
            continue;
        }
        let mut lats = Vec::new();
        let mut upper = 0.0;
        for block in same_named(child(Some(ab), "AngleBasisBlock")) {
            let bounds = child(Some(block), "ThetaBounds");
            let nphis = crate::io::cformat::c_atoi(text(child(Some(block), "nPhis")).trim());
            if nphis <= 0 {
                return Err(SdError::new(SdKind::Data, format!("Illegal phi count in '{bname}'")));
            }
            lats.push((upper, nphis as usize));
            upper = atof(&text(child(bounds, "UpperTheta")));
        }
        lats.push((upper, 0));
        bases.push((bname, lats));
    }
    let find = |n: &str| bases.iter().find(|(b, _)| b.eq_ignore_ascii_case(n)).map(|(_, l)| l.clone());
    let mut result = false;
    for wd in same_named(child(Some(layer), "WavelengthData")) {
        if !text(child(Some(wd), "Wavelength")).eq_ignore_ascii_case("Visible") {
            continue;
        }
        for block in same_named(child(Some(wd), "WavelengthDataBlock")) {
            if !text(child(Some(block), "WavelengthDataDirection")).eq_ignore_ascii_case("Reflection Front") {
                continue;
            }
            let col = text(child(Some(block), "ColumnAngleBasis"));
            let row = text(child(Some(block), "RowAngleBasis"));
            let inc = find(&col).ok_or_else(|| SdError::new(SdKind::Format, format!("Undefined ColumnAngleBasis '{col}'")))?;
            let out = find(&row).ok_or_else(|| SdError::new(SdKind::Format, format!("Undefined RowAngleBasis '{row}'")))?;
            let (ninc, out_psa) = (patch_psa(&inc).len(), patch_psa(&out));
            let nout = out_psa.len();
            let data = text(child(Some(block), "ScatteringData"));
            let vals: Vec<f32> = data
                .split(|c: char| c.is_ascii_whitespace() || c == ',')
                .filter(|w| !w.is_empty())
                .map(|w| atof(w).max(0.0) as f32)
                .collect();
            if vals.len() < ninc * nout {
                return Err(SdError::new(SdKind::Format, format!("Bad/missing BSDF ScatteringData in '{name}'")));
            }
            // value(o, i) as the library stores it.
            let value = |o: usize, i: usize| if rows { vals[i * nout + o] } else { vals[o * ninc + i] };
            let mut max_hemi = 0.0f64;
            for i in 0..ninc {
                let hemi: f64 = (0..nout).rev().map(|o| out_psa[o] * f64::from(value(o, i))).sum();
                max_hemi = max_hemi.max(hemi);
            }
            let ymin = vals[..ninc * nout].iter().copied().fold(f32::INFINITY, f32::min);
            if f64::from(ymin) > 0.01 / std::f64::consts::PI {
                max_hemi -= std::f64::consts::PI * f64::from(ymin);
            }
            result = max_hemi > 0.001;
        }
    }
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_lose_directory_and_suffix() {
        assert_eq!(clip_name("blinds20c.xml"), "blinds20c");
        assert_eq!(clip_name("a.b.xml"), "a.b");
        assert_eq!(clip_name("x.xml"), "x.xml");
    }

    #[test]
    fn klems_patches_cover_the_hemisphere() {
        for (_, lats) in BASES {
            let total: f64 = patch_psa(lats).iter().sum();
            assert!((total - std::f64::consts::PI).abs() < 1e-12);
        }
    }
}
