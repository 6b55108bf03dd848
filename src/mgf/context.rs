//! The MGF context: named and unnamed colours, materials and vertices,
//! the entities that set them (`c cxy cspec cct cmix`, `m rd td ed rs ts ir
//! sides`, `v p n`), and the object-name stack (`o`).

use std::collections::HashMap;

use super::color::{mix, Color, Rand48};
use super::words::{atof, atoi, is_flt, is_int, is_name};
use super::MgError;
use crate::Vec3;

/// A material as the MGF library keeps it (floats, as its C struct has).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Non-zero when changed since a client last looked (and reset it).
    pub clock: i32,
    /// One-sided surface.
    pub sided: bool,
    pub nr: f32,
    pub ni: f32,
    pub rd: f32,
    pub rd_c: Color,
    pub td: f32,
    pub td_c: Color,
    pub ed: f32,
    pub ed_c: Color,
    pub rs: f32,
    pub rs_c: Color,
    pub rs_a: f32,
    pub ts: f32,
    pub ts_c: Color,
    pub ts_a: f32,
}

impl Default for Material {
    fn default() -> Material {
        Material {
            clock: 1,
            sided: false,
            nr: 1.0,
            ni: 0.0,
            rd: 0.0,
            rd_c: Color::default(),
            td: 0.0,
            td_c: Color::default(),
            ed: 0.0,
            ed_c: Color::default(),
            rs: 0.0,
            rs_c: Color::default(),
            rs_a: 0.0,
            ts: 0.0,
            ts_c: Color::default(),
            ts_a: 0.0,
        }
    }
}

/// A vertex: point and (unit or zero) normal.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vertex {
    pub p: Vec3,
    pub n: Vec3,
}

/// One kind of named context with its unnamed member and the current one.
#[derive(Clone, Debug, Default)]
pub struct Table<T> {
    named: HashMap<String, T>,
    unnamed: T,
    /// The current member's name, `None` for the unnamed one.
    pub current: Option<String>,
}

impl<T: Clone + Default> Table<T> {
    pub fn current(&self) -> &T {
        match &self.current {
            Some(n) => self.named.get(n).unwrap_or(&self.unnamed),
            None => &self.unnamed,
        }
    }

    pub fn current_mut(&mut self) -> &mut T {
        match &self.current {
            Some(n) => self.named.get_mut(n).unwrap_or(&mut self.unnamed),
            None => &mut self.unnamed,
        }
    }

    pub fn get(&self, name: &str) -> Option<&T> {
        self.named.get(name)
    }

    /// The `c`, `m` and `v` entities: select the unnamed member (reset),
    /// re-select a named one, or (re)define one from the default or from a
    /// template. Gives true when the member was (re)defined.
    fn select(&mut self, av: &[&str], reset_clock: impl Fn(&mut T, i32), clock: impl Fn(&T) -> i32) -> Result<(), MgError> {
        if av.len() > 4 {
            return Err(MgError::Argc);
        }
        if av.len() == 1 {
            self.unnamed = T::default();
            self.current = None;
            return Ok(());
        }
        if !is_name(av[1]) {
            return Err(MgError::Ill);
        }
        let name = av[1].to_string();
        if av.len() == 2 || (av.len() == 4 && av[1] == av[3]) {
            if !self.named.contains_key(&name) {
                return Err(MgError::Undef);
            }
            self.current = Some(name);
            return Ok(());
        }
        // C selects the (possibly new) entry before checking the `=`.
        if av[2] != "=" {
            if self.named.contains_key(&name) {
                self.current = Some(name);
            }
            return Err(MgError::Type);
        }
        let old = self.named.get(&name).map_or(0, &clock);
        let value = if av.len() == 3 {
            T::default()
        } else {
            match self.named.get(av[3]) {
                Some(t) => t.clone(),
                None => {
                    self.named.entry(name.clone()).or_insert_with(|| {
                        let mut t = T::default();
                        reset_clock(&mut t, 0);
                        t
                    });
                    self.current = Some(name);
                    return Err(MgError::Undef);
                }
            }
        };
        let mut value = value;
        reset_clock(&mut value, old + 1);
        self.named.insert(name.clone(), value);
        self.current = Some(name);
        Ok(())
    }
}

/// Colour, material and vertex contexts with the object names and the
/// random generator the colour code dithers with.
#[derive(Debug, Default)]
pub struct Context {
    pub colors: Table<Color>,
    pub materials: Table<Material>,
    pub vertices: Table<Vertex>,
    pub objects: Vec<String>,
    pub rng: Rand48,
}

fn flt(s: &str) -> Result<f64, MgError> {
    if is_flt(s) { Ok(atof(s)) } else { Err(MgError::Type) }
}

impl Context {
    /// The current colour's name (`None` for the unnamed colour).
    pub fn color_name(&self) -> Option<&str> {
        self.colors.current.as_deref()
    }

    /// A colour entity: `c`, `cxy`, `cspec`, `cct` or `cmix`.
    pub fn color(&mut self, av: &[&str]) -> Result<(), MgError> {
        let ac = av.len();
        match av[0] {
            "c" => self.colors.select(av, |_, _| {}, |_| 0),
            "cxy" => {
                if ac != 3 {
                    return Err(MgError::Argc);
                }
                if !is_flt(av[1]) || !is_flt(av[2]) {
                    return Err(MgError::Type);
                }
                let c = self.colors.current_mut();
                c.set_xy(atof(av[1]) as f32, atof(av[2]) as f32);
                let (x, y) = (f64::from(c.cx), f64::from(c.cy));
                if x < 0.0 || y < 0.0 || f64::from(c.cx + c.cy) > 1.0 {
                    return Err(MgError::Ill);
                }
                Ok(())
            }
            "cspec" => {
                if ac < 5 {
                    return Err(MgError::Argc);
                }
                let wlmin = flt(av[1])?;
                let wlmax = flt(av[2])?;
                let mut va = Vec::with_capacity(ac - 3);
                for w in av[3..].iter().rev() {
                    va.push(flt(w)? as f32);
                }
                va.reverse();
                let rng = &mut self.rng;
                let c = match &self.colors.current {
                    Some(n) => self.colors.named.get_mut(n).unwrap_or(&mut self.colors.unnamed),
                    None => &mut self.colors.unnamed,
                };
                if c.set_spectrum(wlmin, wlmax, &va, rng) <= crate::FTINY {
                    return Err(MgError::Ill);
                }
                Ok(())
            }
            "cct" => {
                if ac != 2 {
                    return Err(MgError::Argc);
                }
                let t = flt(av[1])?;
                let rng = &mut self.rng;
                let c = match &self.colors.current {
                    Some(n) => self.colors.named.get_mut(n).unwrap_or(&mut self.colors.unnamed),
                    None => &mut self.colors.unnamed,
                };
                if !c.set_blackbody(t, rng) {
                    return Err(MgError::Ill);
                }
                Ok(())
            }
            "cmix" => {
                if ac < 5 || !(ac - 1).is_multiple_of(2) {
                    return Err(MgError::Argc);
                }
                let mut wsum = flt(av[1])?;
                let mut acc = self.colors.get(av[2]).cloned().ok_or(MgError::Undef)?;
                *self.colors.current_mut() = acc.clone();
                let mut i = 3;
                while i < ac {
                    let w = flt(av[i])?;
                    let mut other = self.colors.get(av[i + 1]).cloned().ok_or(MgError::Undef)?;
                    acc = mix(wsum, &mut acc, w, &mut other, &mut self.rng);
                    // The library converts the named colour in place.
                    self.colors.named.insert(av[i + 1].to_string(), other);
                    *self.colors.current_mut() = acc.clone();
                    wsum += w;
                    i += 2;
                }
                if wsum <= 0.0 {
                    return Err(MgError::Ill);
                }
                Ok(())
            }
            _ => Err(MgError::Unk),
        }
    }

    /// A material entity: `m`, `ir`, `rd`, `ed`, `td`, `rs`, `ts`, `sides`.
    pub fn material(&mut self, av: &[&str]) -> Result<(), MgError> {
        let ac = av.len();
        let color = self.colors.current().clone();
        let need = |n: usize| if ac == n { Ok(()) } else { Err(MgError::Argc) };
        match av[0] {
            "m" => self.materials.select(av, |m, c| m.clock = c, |m| m.clock),
            "ir" => {
                need(3)?;
                if !is_flt(av[1]) || !is_flt(av[2]) {
                    return Err(MgError::Type);
                }
                let m = self.materials.current_mut();
                m.nr = atof(av[1]) as f32;
                m.ni = atof(av[2]) as f32;
                if f64::from(m.nr) <= crate::FTINY {
                    return Err(MgError::Ill);
                }
                m.clock += 1;
                Ok(())
            }
            "rd" | "td" | "ed" => {
                need(2)?;
                let v = flt(av[1])? as f32;
                let m = self.materials.current_mut();
                let (slot, col, upper) = match av[0] {
                    "rd" => (&mut m.rd, &mut m.rd_c, true),
                    "td" => (&mut m.td, &mut m.td_c, true),
                    _ => (&mut m.ed, &mut m.ed_c, false),
                };
                *slot = v;
                if v < 0.0 || (upper && v > 1.0) {
                    return Err(MgError::Ill);
                }
                *col = color;
                m.clock += 1;
                Ok(())
            }
            "rs" | "ts" => {
                need(3)?;
                if !is_flt(av[1]) || !is_flt(av[2]) {
                    return Err(MgError::Type);
                }
                let (v, a) = (atof(av[1]) as f32, atof(av[2]) as f32);
                let m = self.materials.current_mut();
                let (slot, rough, col) = if av[0] == "rs" {
                    (&mut m.rs, &mut m.rs_a, &mut m.rs_c)
                } else {
                    (&mut m.ts, &mut m.ts_a, &mut m.ts_c)
                };
                *slot = v;
                *rough = a;
                if !(0.0..=1.0).contains(&v) || a < 0.0 {
                    return Err(MgError::Ill);
                }
                *col = color;
                m.clock += 1;
                Ok(())
            }
            "sides" => {
                need(2)?;
                if !is_int(av[1]) {
                    return Err(MgError::Type);
                }
                let m = self.materials.current_mut();
                m.sided = match atoi(av[1]) {
                    1 => true,
                    2 => false,
                    _ => return Err(MgError::Ill),
                };
                m.clock += 1;
                Ok(())
            }
            _ => Err(MgError::Unk),
        }
    }

    /// A vertex entity: `v`, `p` or `n`.
    pub fn vertex(&mut self, av: &[&str]) -> Result<(), MgError> {
        let ac = av.len();
        match av[0] {
            "v" => self.vertices.select(av, |_, _| {}, |_| 0),
            "p" | "n" => {
                if ac != 4 {
                    return Err(MgError::Argc);
                }
                if !av[1..].iter().all(|w| is_flt(w)) {
                    return Err(MgError::Type);
                }
                let mut v = Vec3::new(atof(av[1]), atof(av[2]), atof(av[3]));
                let vx = self.vertices.current_mut();
                if av[0] == "p" {
                    vx.p = v;
                } else {
                    crate::wavefront::normalize_as_built(&mut v);
                    vx.n = v;
                }
                Ok(())
            }
            _ => Err(MgError::Unk),
        }
    }

    /// The `o` entity: push a name, or pop one.
    pub fn object(&mut self, av: &[&str]) -> Result<(), MgError> {
        match av.len() {
            1 => self.objects.pop().map(|_| ()).ok_or(MgError::Cntxt),
            2 if is_name(av[1]) => {
                self.objects.push(av[1].to_string());
                Ok(())
            }
            2 => Err(MgError::Ill),
            _ => Err(MgError::Argc),
        }
    }

    /// A named vertex.
    pub fn vertex_named(&self, name: &str) -> Option<Vertex> {
        self.vertices.get(name).copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn materials_copy_templates_and_count_changes() {
        let mut c = Context::default();
        c.material(&["m", "a", "="]).unwrap();
        c.material(&["rd", "0.5"]).unwrap();
        c.material(&["m", "b", "=", "a"]).unwrap();
        assert_eq!(c.materials.current().rd, 0.5);
        assert_eq!(c.material(&["m", "zz"]), Err(MgError::Undef));
        assert_eq!(c.material(&["rd", "2"]), Err(MgError::Ill));
        assert_eq!(c.material(&["m", "b", "x"]), Err(MgError::Type));
    }

    #[test]
    fn vertices_take_points_and_unit_normals() {
        let mut c = Context::default();
        c.vertex(&["v", "a", "="]).unwrap();
        c.vertex(&["p", "1", "2", "3"]).unwrap();
        c.vertex(&["n", "0", "0", "2"]).unwrap();
        let v = c.vertex_named("a").unwrap();
        assert_eq!(v.p, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(v.n, Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(c.vertex(&["p", "1", "x", "3"]), Err(MgError::Type));
    }

    #[test]
    fn objects_push_and_pop() {
        let mut c = Context::default();
        assert_eq!(c.object(&["o"]), Err(MgError::Cntxt));
        c.object(&["o", "box"]).unwrap();
        assert_eq!(c.object(&["o", "9x"]), Err(MgError::Ill));
        c.object(&["o"]).unwrap();
    }
}
