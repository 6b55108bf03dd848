//! rtrace's output specification (`-o` letters) and the writing of one
//! record in the a/f/d/c formats (`rtrace-rpict-cli.md` §3.2–§3.3).

use crate::options::defaults::write_c_exp;
use crate::render::RayRecord;
use crate::render::options::ModifierList;
use crate::scene::Scene;
use crate::{Color, Error, Result};

/// One `-o` letter's field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Origin,
    Direction,
    Value,
    Contribution,
    Weight,
    Coefficient,
    Length,
    FirstLength,
    Uv,
    Point,
    Normal,
    GeometricNormal,
    Surface,
    Modifier,
    Material,
    Mirrored,
    MirroredLength,
    Unmirrored,
    UnmirroredLength,
    Tilde,
}

impl Field {
    fn of(letter: char) -> Option<Field> {
        Some(match letter {
            'o' => Field::Origin,
            'd' => Field::Direction,
            'v' => Field::Value,
            'V' => Field::Contribution,
            'w' => Field::Weight,
            'W' => Field::Coefficient,
            'l' => Field::Length,
            'L' => Field::FirstLength,
            'c' => Field::Uv,
            'p' => Field::Point,
            'n' => Field::Normal,
            'N' => Field::GeometricNormal,
            's' => Field::Surface,
            'm' => Field::Modifier,
            'M' => Field::Material,
            'r' => Field::Mirrored,
            'R' => Field::MirroredLength,
            'x' => Field::Unmirrored,
            'X' => Field::UnmirroredLength,
            '~' => Field::Tilde,
            _ => return None,
        })
    }

    /// Values in NCOMP (colours count 3).
    pub fn components(self) -> usize {
        match self {
            Field::Origin | Field::Direction | Field::Point | Field::Normal | Field::GeometricNormal => 3,
            Field::Value | Field::Contribution | Field::Coefficient | Field::Mirrored | Field::Unmirrored => 3,
            Field::Uv => 2,
            Field::Tilde => 0,
            _ => 1,
        }
    }

    /// Whether the field needs shading (Radiance clears `castonly` for it).
    fn needs_shading(self) -> bool {
        matches!(
            self,
            Field::Value
                | Field::Contribution
                | Field::Coefficient
                | Field::Length
                | Field::Normal
                | Field::Mirrored
                | Field::MirroredLength
                | Field::Unmirrored
                | Field::UnmirroredLength
        )
    }
}

/// The word `-defaults` prints for an output letter.
pub fn letter_word(letter: char) -> Option<&'static str> {
    Some(match letter {
        't' | 'T' => "trace",
        'o' => "origin",
        'd' => "direction",
        'r' => "reflect_contrib",
        'R' => "reflect_length",
        'x' => "unreflect_contrib",
        'X' => "unreflect_length",
        'v' => "value",
        'V' => "contribution",
        'l' => "length",
        'L' => "first_length",
        'p' => "point",
        'n' => "normal",
        'N' => "unperturbed_normal",
        's' => "surface",
        'w' => "weight",
        'W' => "coefficient",
        'm' => "modifier",
        'M' => "material",
        '~' => "tilde",
        _ => return None,
    })
}

/// A parsed `-o` specification.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OutputSpec {
    /// Fields of the final record of each input ray.
    pub primary: Vec<Field>,
    /// Fields of the per-ray trace lines (empty: no trace lines).
    pub trace: Vec<Field>,
    /// `T` seen: shadow rays are traced too.
    pub trace_shadow: bool,
    /// Only ray casting is needed (no letter asks for shading).
    pub cast_only: bool,
}

impl OutputSpec {
    /// Parse the letters after `-o`, as Radiance's setrtoutput; `t`/`T`
    /// as the last letter is ignored, a later `t` restarts the trace list.
    pub fn parse(spec: &str) -> Result<OutputSpec> {
        if spec.is_empty() {
            return Err(Error::user("empty output specification"));
        }
        let mut out = OutputSpec { cast_only: true, ..OutputSpec::default() };
        let mut in_trace = false;
        let letters: Vec<char> = spec.chars().collect();
        for (k, &letter) in letters.iter().enumerate() {
            if letter == 't' || letter == 'T' {
                out.trace_shadow |= letter == 'T';
                if k + 1 < letters.len() {
                    in_trace = true;
                    out.trace.clear();
                    out.cast_only = false;
                }
                continue;
            }
            let field = Field::of(letter).ok_or_else(|| {
                Error::user(format!("unrecognized output option '{letter}'"))
            })?;
            out.cast_only &= !field.needs_shading();
            if in_trace { out.trace.push(field) } else { out.primary.push(field) }
        }
        Ok(out)
    }

    /// NCOMP: the final record's values, 0 when trace lines are printed.
    pub fn ncomp(&self) -> usize {
        if !self.trace.is_empty() {
            return 0;
        }
        self.primary.iter().map(|f| f.components()).sum()
    }
}

/// rtrace's output format letter (`-f?o`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Ascii,
    Float,
    Double,
    Rgbe,
}

impl Format {
    pub fn from_letter(letter: u8) -> Option<Format> {
        Some(match letter {
            b'a' => Format::Ascii,
            b'f' => Format::Float,
            b'd' => Format::Double,
            b'c' => Format::Rgbe,
            _ => return None,
        })
    }

    /// The name `FORMAT=` and `-defaults` use.
    pub fn name(self) -> &'static str {
        match self {
            Format::Ascii => "ascii",
            Format::Float => "float",
            Format::Double => "double",
            Format::Rgbe => "32-bit_rle_rgbe",
        }
    }
}

/// Writes records of one output specification and format.
#[derive(Clone, Debug)]
pub struct RecordWriter {
    pub spec: OutputSpec,
    pub format: Format,
    /// `-te`/`-ti`: which trace lines to print, by the hit object's modifier.
    pub trace_filter: ModifierList,
}

impl RecordWriter {
    /// Append the trace lines (if any) then the final record of one ray.
    pub fn write_ray(&self, out: &mut Vec<u8>, primary: &RayRecord, trace: &[RayRecord], scene: &Scene) {
        if !self.spec.trace.is_empty() {
            for rec in trace.iter().filter(|r| self.traced(r, scene)) {
                out.extend(std::iter::repeat_n(b'\t', rec.depth as usize));
                self.write_fields(out, &self.spec.trace, rec, scene);
            }
        }
        self.write_fields(out, &self.spec.primary, primary, scene);
    }

    /// Is a traced ray printed (`ourtrace`)? Every ray the trace holds,
    /// shadow rays included: with `t` as with `T` Radiance prints a shadow
    /// ray that met another surface than its source (and the rays that
    /// continue it); `T` only adds those that reached it.
    fn traced(&self, rec: &RayRecord, scene: &Scene) -> bool {
        let in_list = |names: &Vec<String>| {
            rec.modifier.and_then(|m| scene.objects.get(m)).is_some_and(|o| names.iter().any(|n| *n == o.name))
        };
        match (&self.trace_filter, rec.surface) {
            (ModifierList::None, _) => true,
            (ModifierList::Include(_), None) => false,
            (ModifierList::Exclude(_), None) => true,
            (ModifierList::Include(names), Some(_)) => in_list(names),
            (ModifierList::Exclude(names), Some(_)) => !in_list(names),
        }
    }

    /// Append one record's fields (a line, in ascii).
    pub fn write_fields(&self, out: &mut Vec<u8>, fields: &[Field], rec: &RayRecord, scene: &Scene) {
        if fields.is_empty() {
            return;
        }
        for &field in fields {
            self.write_field(out, field, rec, scene);
        }
        if self.format == Format::Ascii {
            out.push(b'\n');
        }
    }

    fn write_field(&self, out: &mut Vec<u8>, field: Field, rec: &RayRecord, scene: &Scene) {
        let hit = rec.surface.is_some();
        let name = |i: Option<usize>| i.and_then(|i| scene.objects.get(i)).map(|o| o.name.as_str());
        match field {
            Field::Origin => self.reals(out, &rec.origin.to_array()),
            Field::Direction => self.reals(out, &rec.direction.to_array()),
            Field::Value => self.color(out, rec.value),
            Field::Contribution => self.color(out, rec.contribution),
            Field::Coefficient => self.color(out, rec.coefficient),
            Field::Mirrored => self.color(out, rec.mirrored),
            Field::Unmirrored => self.color(out, rec.unmirrored),
            Field::Weight => self.reals(out, &[rec.weight as f32 as f64]),
            Field::Length => self.reals(out, &[rec.effective_length]),
            Field::FirstLength => self.reals(out, &[rec.first_length]),
            Field::MirroredLength => self.reals(out, &[rec.mirrored_length]),
            Field::UnmirroredLength => self.reals(out, &[rec.unmirrored_length]),
            Field::Uv => self.reals(out, &rec.uv),
            Field::Point => self.reals(out, &rec.point.to_array()),
            Field::Normal => self.reals(out, &if hit { rec.normal.to_array() } else { [0.0; 3] }),
            Field::GeometricNormal => {
                self.reals(out, &if hit { rec.geometric_normal.to_array() } else { [0.0; 3] })
            }
            Field::Surface => word(out, if hit { name(rec.surface).unwrap_or("*") } else { "*" }),
            Field::Modifier => word(out, if hit { name(rec.modifier).unwrap_or("void") } else { "*" }),
            Field::Material => word(out, if hit { name(rec.material).unwrap_or("void") } else { "*" }),
            Field::Tilde => word(out, "~"),
        }
    }

    /// Colours are single precision in Radiance.
    fn color(&self, out: &mut Vec<u8>, c: Color) {
        let c32 = [c.x as f32 as f64, c.y as f32 as f64, c.z as f32 as f64];
        match self.format {
            Format::Rgbe => out.extend_from_slice(&crate::io::picture::rgbe(c32)),
            _ => self.reals(out, &c32),
        }
    }

    fn reals(&self, out: &mut Vec<u8>, values: &[f64]) {
        for &v in values {
            match self.format {
                Format::Ascii => {
                    write_c_exp(out, v, 6);
                    out.push(b'\t');
                }
                Format::Float => out.extend_from_slice(&(v as f32).to_ne_bytes()),
                Format::Double => out.extend_from_slice(&v.to_ne_bytes()),
                // Only colours reach a `c` record (checked when parsing).
                Format::Rgbe => {}
            }
        }
    }
}

fn word(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(s.as_bytes());
    out.push(b'\t');
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    #[test]
    fn specs() {
        let s = OutputSpec::parse("ovtodw").unwrap();
        assert_eq!(s.primary, vec![Field::Origin, Field::Value]);
        assert_eq!(s.trace, vec![Field::Origin, Field::Direction, Field::Weight]);
        assert_eq!(s.ncomp(), 0);
        let s = OutputSpec::parse("ovt").unwrap();
        assert!(s.trace.is_empty());
        assert_eq!(s.ncomp(), 6);
        assert!(OutputSpec::parse("oL").unwrap().cast_only);
        assert!(!OutputSpec::parse("on").unwrap().cast_only);
        assert_eq!(OutputSpec::parse("ovtotd").unwrap().trace, vec![Field::Direction]);
        assert_eq!(
            OutputSpec::parse("vq").unwrap_err().message,
            "unrecognized output option 'q'"
        );
        assert_eq!(OutputSpec::parse("vodVwWlLcpnNsmMrRxX~").unwrap().ncomp(), 40);
    }


    #[test]
    fn missed_ray_ascii_record() {
        let w = RecordWriter {
            spec: OutputSpec::parse("vsmw~").unwrap(),
            format: Format::Ascii,
            trace_filter: ModifierList::None,
        };
        let mut out = Vec::new();
        let rec = RayRecord::missed(Vec3::ZERO, Vec3::Z);
        w.write_ray(&mut out, &rec, &[], &Scene::default());
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "0.000000e+00\t0.000000e+00\t0.000000e+00\t*\t*\t1.000000e+00\t~\t\n"
        );
    }
}
