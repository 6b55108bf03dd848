//! Entities expressed in others, as the MGF library does for a client that
//! lacks them: a face with holes (`fh`) as one face whose outline runs
//! into each hole and back, a torus as cones (an outer and an inner ring
//! of them), a prism as side faces and two caps. The vertices these make
//! (`_tv1`, `_tv2`, `_pv1`…) are ordinary named vertices, written with
//! `%.12g` coordinates as the library writes them.

use super::words::{atof, g12, is_flt};
use super::parser::Reader;
use super::{Handler, MgError};
use crate::Vec3;

const QCDIVS: i32 = 5;

impl Reader {
    fn vertex_of(&self, name: &str) -> Result<super::context::Vertex, MgError> {
        self.state.ctx.vertex_named(name).ok_or(MgError::Undef)
    }

    /// Define vertex `name` at `p` (copying the normal of `from`, or
    /// keeping its own when `from` is `None`).
    fn put_vertex(&mut self, h: &mut dyn Handler, name: &str, from: Option<&str>, p: [String; 3]) -> Result<(), MgError> {
        match from {
            Some(src) => self.handle(h, &["v", name, "=", src])?,
            None => self.handle(h, &["v", name])?,
        }
        self.handle(h, &["p", &p[0], &p[1], &p[2]])
    }

    pub(super) fn face_with_holes(&mut self, h: &mut dyn Handler, av: &[&str]) -> Result<(), MgError> {
        let ac = av.len();
        let mut out: Vec<&str> = vec!["f"];
        let mut last_perimeter = 0;
        let mut i = 1;
        while i < ac {
            if av[i].starts_with('-') {
                if i < 4 {
                    return Err(MgError::Argc);
                }
                if i >= ac - 1 {
                    break;
                }
                if last_perimeter == 0 {
                    last_perimeter = i - 1;
                }
                let mut j = i + 1;
                while j < ac - 1 && !av[j + 1].starts_with('-') {
                    j += 1;
                }
                if j - i < 3 {
                    return Err(MgError::Argc);
                }
                out.push(av[j]);
            } else {
                out.push(av[i]);
            }
            i += 1;
        }
        if last_perimeter != 0 {
            out.push(av[last_perimeter]);
        }
        self.handle(h, &out)
    }

    pub(super) fn torus(&mut self, h: &mut dyn Handler, av: &[&str]) -> Result<(), MgError> {
        if av.len() != 4 {
            return Err(MgError::Argc);
        }
        let cv = self.vertex_of(av[1])?;
        if cv.n.dot(cv.n) <= crate::FTINY * crate::FTINY {
            return Err(MgError::Ill);
        }
        if !is_flt(av[2]) || !is_flt(av[3]) {
            return Err(MgError::Type);
        }
        let mut minrad = atof(av[2]);
        if minrad.abs() <= crate::FTINY {
            minrad = 0.0;
        }
        let maxrad = atof(av[3]);
        let sgn = if minrad > 0.0 {
            1.0
        } else if minrad < 0.0 {
            -1.0
        } else if maxrad > 0.0 {
            1.0
        } else if maxrad < 0.0 {
            -1.0
        } else {
            return Err(MgError::Ill);
        };
        if sgn * (maxrad - minrad) <= 0.0 {
            return Err(MgError::Ill);
        }
        let (p, n) = (cv.p, cv.n);
        let along = |f: f64| -> [String; 3] { [0, 1, 2].map(|j| g12(p[j] + f * n[j])) };
        let half = 0.5 * sgn * (maxrad - minrad);
        self.put_vertex(h, "_tv2", Some(av[1]), along(half))?;
        let avgrad = 0.5 * (minrad + maxrad);
        let mut r2 = g12(avgrad);
        let quarter = std::f64::consts::PI / 2.0 / f64::from(QCDIVS);
        let mut i = 1;
        while i <= 2 * QCDIVS {
            let theta = f64::from(i) * quarter;
            self.handle(h, &["v", "_tv1", "=", "_tv2"])?;
            self.put_vertex(h, "_tv2", None, along(half * theta.cos()))?;
            let r1 = std::mem::replace(&mut r2, g12(avgrad + 0.5 * (maxrad - minrad) * theta.sin()));
            self.handle(h, &["cone", "_tv1", &r1, "_tv2", &r2])?;
            i += 1;
        }
        r2 = g12(-0.5 * (minrad + maxrad));
        while i <= 4 * QCDIVS {
            let theta = f64::from(i) * quarter;
            let pt = along(half * theta.cos());
            self.handle(h, &["v", "_tv1", "=", "_tv2"])?;
            self.put_vertex(h, "_tv2", None, pt)?;
            let r1 = std::mem::replace(&mut r2, g12(-avgrad - 0.5 * (maxrad - minrad) * theta.sin()));
            self.handle(h, &["cone", "_tv1", &r1, "_tv2", &r2])?;
            i += 1;
        }
        Ok(())
    }

    pub(super) fn prism(&mut self, h: &mut dyn Handler, av: &[&str]) -> Result<(), MgError> {
        let ac = av.len();
        if ac < 5 {
            return Err(MgError::Argc);
        }
        if !is_flt(av[ac - 1]) {
            return Err(MgError::Type);
        }
        let length = atof(av[ac - 1]);
        if length.abs() <= crate::FTINY {
            return Err(MgError::Ill);
        }
        let cv0 = self.vertex_of(av[1])?;
        let mut has_normal = false;
        let mut norm = Vec3::ZERO;
        let mut v1 = Vec3::ZERO;
        for name in &av[2..ac - 1] {
            let cv = self.vertex_of(name)?;
            has_normal |= cv.n.dot(cv.n) > crate::FTINY * crate::FTINY;
            let v2 = cv.p - cv0.p;
            norm += crate::oconv::overlap::cross(v1, v2);
            v1 = v2;
        }
        if crate::wavefront::normalize_as_built(&mut norm) == 0.0 {
            return Err(MgError::Ill);
        }
        let moved: Vec<String> = (1..ac - 1).map(|i| format!("_pv{i}")).collect();
        for (k, name) in av[1..ac - 1].iter().enumerate() {
            let cv = self.vertex_of(name)?;
            let p = [0, 1, 2].map(|j| g12(cv.p[j] - length * norm[j]));
            self.put_vertex(h, &moved[k], Some(name), p)?;
        }
        let n = ac - 2;
        // Side faces, each from one edge of the base to the moved copy.
        let (mut prev_base, mut prev_moved) = (av[ac - 2], moved[n - 1].as_str());
        for k in 0..n {
            self.handle(h, &["f", &moved[k], av[k + 1], prev_base, prev_moved])?;
            prev_base = av[k + 1];
            prev_moved = &moved[k];
        }
        // The moved cap, reversed, normals zeroed when any were given.
        for name in &moved {
            if has_normal {
                self.handle(h, &["v", name])?;
                self.handle(h, &["n", "0", "0", "0"])?;
            }
        }
        let mut top = vec!["f"];
        top.extend(moved.iter().rev().map(String::as_str));
        self.handle(h, &top)?;
        // The base cap, through normal-less copies when needed.
        let mut bottom = vec!["f"];
        if has_normal {
            for (k, name) in av[1..ac - 1].iter().enumerate() {
                self.handle(h, &["v", &moved[k], "=", name])?;
                self.handle(h, &["n", "0", "0", "0"])?;
            }
            bottom.extend(moved.iter().map(String::as_str));
        } else {
            bottom.extend_from_slice(&av[1..ac - 1]);
        }
        self.handle(h, &bottom)
    }
}
