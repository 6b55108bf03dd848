//! Tensor trees: variable-resolution BSDFs (bsdf_t.c's `SDTre`), a 3-D
//! (isotropic: the incident direction's polar position and the exiting
//! direction's square) or 4-D (incident square, exiting square) tree of
//! hypercubes over the unit cube, each a value or a grid of values.
//! Directions map to squares by Shirley and Chiu's map ([`super::disk`]).
//!
//! What a component gives: the value for a pair of directions (with
//! Radiance's tiny position-dependent perturbation), the projected solid
//! angle of the cell a pair or a direction falls in, and cumulative
//! distributions over the exiting cells of one incident direction, walked
//! in Hilbert-curve order, to sample from.

use std::f64::consts::PI;
use std::collections::HashMap;
use std::sync::{Arc, RwLock};

use crate::bsdf::disk::{disk_to_square, square_to_disk};
use crate::bsdf::sample::{hilbert_cell_bits, hilbert_index_bits};
use crate::bsdf::Query;
use crate::{Vec3, FTINY};

/// The deepest tree read (cells of 2⁻²⁴): a guard against nesting without end.
const MAX_DEPTH: usize = 24;
/// The most values one grid may hold.
const MAX_GRID: usize = 1 << 24;
/// Cell widths in the cumulative distributions: 16-bit fixed point.
const IW_BITS: u32 = 16;
const IW_MAX: f64 = 65536.0;
const CUML_MAX: u32 = u32::MAX;

#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// 2ⁿ subtrees; bit i of a child's index is its half along dimension i.
    Branch(Vec<Node>),
    /// 2^(n·log2) values, dimension 0 most significant in the index.
    Grid { log2: u32, values: Vec<f32> },
}

/// Which scattering a tree holds (`SD_FREFL` …).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    FrontReflection,
    BackReflection,
    FrontTransmission,
    BackTransmission,
}

/// A cumulative distribution for one incident cell.
#[derive(Debug)]
pub struct TreeCdist {
    /// The incident cell (both coordinates; the second repeats the first
    /// for isotropic trees).
    clim: [[f64; 2]; 2],
    pub max_psa: f64,
    side: Side,
    isotropic: bool,
    pub total: f64,
    /// (Hilbert index of a cell's entry corner, cumulative sum before it),
    /// then a last entry of all ones.
    entries: Vec<(u32, u32)>,
}

impl TreeCdist {
    /// The projected solid angle of the incident cell.
    pub fn min_psa(&self) -> f64 {
        PI * (self.clim[0][1] - self.clim[0][0]) * (self.clim[1][1] - self.clim[1][0])
    }
}

pub struct TensorTree {
    pub ndim: usize,
    pub side: Side,
    pub root: Node,
    /// Incident coordinates are quantised to this before looking up a
    /// distribution (1/256 or the smallest cell).
    quantum: f64,
    /// Distributions made so far, by side and quantised incident position
    /// (Radiance searches a list by the incident cell; a distribution
    /// depends only on the cell, so the position's quantum identifies it).
    cache: RwLock<HashMap<(bool, u64, u64), Arc<TreeCdist>>>,
}

impl Clone for TensorTree {
    fn clone(&self) -> TensorTree {
        TensorTree { ndim: self.ndim, side: self.side, root: self.root.clone(), quantum: self.quantum, cache: RwLock::new(HashMap::new()) }
    }
}

impl PartialEq for TensorTree {
    fn eq(&self, o: &TensorTree) -> bool {
        self.ndim == o.ndim && self.side == o.side && self.root == o.root
    }
}

impl std::fmt::Debug for TensorTree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TensorTree({}-D, {:?})", self.ndim, self.side)
    }
}

/// Reading the nested braces of a tree's `ScatteringData`.
struct Reader<'a> {
    s: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn next_token(&mut self) -> Option<u8> {
        while self.at < self.s.len() && self.s[self.at].is_ascii_whitespace() {
            self.at += 1;
        }
        self.s.get(self.at).copied()
    }

    fn eat(&mut self, c: u8) -> bool {
        if self.next_token() == Some(c) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    /// How many words there are before the next '}' (`count_values`).
    fn count_values(&self) -> usize {
        let mut r = Reader { s: self.s, at: self.at };
        let mut n = 0;
        while let Some(c) = r.next_token() {
            if c == b'}' {
                break;
            }
            while r.at < r.s.len() && !r.s[r.at].is_ascii_whitespace() && r.s[r.at] != b',' && r.s[r.at] != b'}' {
                r.at += 1;
            }
            n += 1;
            r.eat(b',');
        }
        n
    }

    fn node(&mut self, nd: usize, depth: usize) -> Result<Node, String> {
        if depth > MAX_DEPTH {
            return Err("tensor tree nested too deep".into());
        }
        if !self.eat(b'{') {
            return Err("Missing '{' in tensor tree".into());
        }
        let node = if self.next_token() == Some(b'{') {
            let mut kids = Vec::with_capacity(1 << nd);
            for _ in 0..1 << nd {
                kids.push(self.node(nd, depth + 1)?);
            }
            Node::Branch(kids)
        } else {
            let n = self.count_values();
            let bits = (0..=24).step_by(nd).find(|&b| 1usize << b == n);
            let Some(bits) = bits.filter(|_| n <= MAX_GRID) else {
                return Err("Illegal value count in tensor tree".into());
            };
            let rest = std::str::from_utf8(&self.s[self.at..]).map_err(|_| "Real format error in tensor tree".to_string())?;
            let Some((values, used)) = crate::bsdf::xml::numbers_with_length(rest, n) else {
                return Err("Real format error in tensor tree".into());
            };
            self.at += used;
            Node::Grid { log2: (bits / nd) as u32, values: values.into_iter().map(|v| v.max(0.0) as f32).collect() }
        };
        if !self.eat(b'}') {
            return Err("Missing '}' in tensor tree".into());
        }
        self.eat(b',');
        Ok(node)
    }
}

impl Node {
    fn smallest_leaf(&self) -> f64 {
        match self {
            Node::Branch(k) => 0.5 * k.iter().map(|n| n.smallest_leaf()).fold(1.0, f64::min),
            Node::Grid { log2, .. } => 1.0 / (1u64 << log2) as f64,
        }
    }

    fn min_value(&self) -> f32 {
        match self {
            Node::Branch(k) => k.iter().map(|n| n.min_value()).fold(f32::MAX, f32::min),
            Node::Grid { values, .. } => values.iter().copied().fold(f32::MAX, f32::min),
        }
    }

    fn subtract(&mut self, v: f32) {
        match self {
            Node::Branch(k) => k.iter_mut().for_each(|n| n.subtract(v)),
            Node::Grid { values, .. } => values.iter_mut().for_each(|x| *x = (*x - v).max(0.0)),
        }
    }

    /// The leaf at `pos`, and its cell: corner per dimension, then width
    /// (`SDlookupTre`).
    fn lookup(&self, pos: &[f64], nd: usize) -> (f32, [f64; 5]) {
        let mut hc = [0.0; 5];
        hc[nd] = 1.0;
        let mut p = [0.0; 4];
        p[..nd].copy_from_slice(&pos[..nd]);
        let mut node = self;
        loop {
            match node {
                Node::Branch(kids) => {
                    hc[nd] *= 0.5;
                    let mut n = 0;
                    for i in (0..nd).rev() {
                        p[i] *= 2.0;
                        let t = usize::from(p[i] >= 1.0);
                        n |= t << i;
                        p[i] -= t as f64;
                        hc[i] += t as f64 * hc[nd];
                    }
                    node = &kids[n];
                }
                Node::Grid { log2, values } => {
                    if *log2 == 0 {
                        return (values[0], hc);
                    }
                    let res = (1u64 << log2) as f64;
                    let mut n = 0usize;
                    let mut shift = 0;
                    for i in (0..nd).rev() {
                        n += ((res * p[i]) as usize) << shift;
                        shift += log2;
                    }
                    hc[nd] /= res;
                    for i in (0..nd).rev() {
                        hc[i] += (res * p[i]).floor() * hc[nd];
                    }
                    return (values.get(n).copied().unwrap_or(0.0), hc);
                }
            }
        }
    }

    /// Visit the leaves meeting the slice where the dimensions in `mask`
    /// are fixed at `pos` (`SDtraverseTre`): value, cell corner, width.
    fn traverse(&self, nd: usize, pos: &[f64; 4], mask: u32, cmin: [f64; 4], csiz: f64, f: &mut dyn FnMut(f32, &[f64; 4], f64)) {
        match self {
            Node::Branch(kids) => {
                let half = csiz * 0.5;
                for (n, kid) in kids.iter().enumerate().rev() {
                    let mut skip = false;
                    let mut b = cmin;
                    for i in 0..nd {
                        let upper = n & (1 << i) != 0;
                        if mask & (1 << i) != 0 && (pos[i] < cmin[i] + half) == upper {
                            skip = true;
                        }
                        if upper {
                            b[i] = cmin[i] + half;
                        }
                    }
                    if !skip {
                        kid.traverse(nd, pos, mask, b, half, f);
                    }
                }
            }
            Node::Grid { log2, values } => {
                if *log2 == 0 {
                    f(values[0], &cmin, csiz);
                    return;
                }
                let res = 1usize << log2;
                let cs = csiz / res as f64;
                let mut lim = [[0usize; 2]; 4];
                for i in 0..nd {
                    if mask & (1 << i) != 0 {
                        let mut c = ((pos[i] - cmin[i]) / cs).max(0.0) as usize;
                        c -= c >> log2;
                        lim[i] = [c.min(res - 1), c.min(res - 1) + 1];
                    } else {
                        lim[i] = [0, res];
                    }
                }
                let mut idx = [0usize; 4];
                Self::grid_walk(nd, 0, &mut idx, &lim, *log2, values, &cmin, cs, f);
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn grid_walk(nd: usize, d: usize, idx: &mut [usize; 4], lim: &[[usize; 2]; 4], log2: u32, values: &[f32], cmin: &[f64; 4], cs: f64, f: &mut dyn FnMut(f32, &[f64; 4], f64)) {
        if d == nd {
            let mut n = 0usize;
            let mut corner = [0.0; 4];
            for i in 0..nd {
                n = (n << log2) + idx[i];
                corner[i] = cmin[i] + cs * idx[i] as f64;
            }
            f(values.get(n).copied().unwrap_or(0.0), &corner, cs);
            return;
        }
        for k in lim[d][0]..lim[d][1] {
            idx[d] = k;
            Self::grid_walk(nd, d + 1, idx, lim, log2, values, cmin, cs, f);
        }
    }

    /// The average of the leaves over a box of the unit cube (`SDavgTreBox`).
    fn average(&self, nd: usize, bmin: &[f64; 4], bmax: &[f64; 4]) -> f64 {
        for i in 0..nd {
            if bmin[i] >= 1.0 || bmax[i] <= 0.0 || bmin[i] >= bmax[i] {
                return 0.0;
            }
        }
        match self {
            Node::Branch(kids) => {
                let (mut sum, mut wsum) = (0.0, 1e-20);
                for (n, kid) in kids.iter().enumerate().rev() {
                    let mut w = 1.0;
                    let (mut smin, mut smax) = ([0.0; 4], [0.0; 4]);
                    for i in 0..nd {
                        smin[i] = 2.0 * bmin[i];
                        smax[i] = 2.0 * bmax[i];
                        if n & (1 << i) != 0 {
                            smin[i] -= 1.0;
                            smax[i] -= 1.0;
                        }
                        smin[i] = smin[i].max(0.0);
                        smax[i] = smax[i].min(1.0);
                        if smin[i] >= smax[i] {
                            w = 0.0;
                            break;
                        }
                        w *= smax[i] - smin[i];
                    }
                    if w > 1e-10 {
                        sum += w * kid.average(nd, &smin, &smax);
                        wsum += w;
                    }
                }
                sum / wsum
            }
            Node::Grid { log2, values } => {
                let res = 1usize << log2;
                let (mut lo, mut hi) = ([0usize; 4], [0usize; 4]);
                let mut count = 1;
                for i in 0..nd {
                    lo[i] = if bmin[i] <= 0.0 { 0 } else { (res as f64 * bmin[i]) as usize };
                    hi[i] = if bmax[i] >= 1.0 { res } else { (res as f64 * bmax[i] + 0.999999) as usize };
                    count *= hi[i].saturating_sub(lo[i]);
                }
                if count == 0 {
                    return 0.0;
                }
                let mut sum = 0.0;
                let lim: [[usize; 2]; 4] = std::array::from_fn(|i| [lo[i], hi[i]]);
                let mut idx = [0usize; 4];
                Self::grid_walk(nd, 0, &mut idx, &lim, *log2, values, &[0.0; 4], 0.0, &mut |v, _, _| sum += v as f64);
                sum / count as f64
            }
        }
    }
}

/// Radiance's spin of a vector about z by `theta` (right-handed).
fn spin_z(v: Vec3, theta: f64) -> Vec3 {
    if theta == 0.0 {
        return v;
    }
    let (s, c) = theta.sin_cos();
    let along = v.z * (1.0 - c);
    let perp = Vec3::Z.cross(v);
    v * c + Vec3::Z * along + perp * s
}

/// The fraction of `x` (`x − (int)x`).
fn pfrac(x: f64) -> f64 {
    x - x.trunc()
}

impl TensorTree {
    /// A tree from a `ScatteringData` text.
    pub fn parse(text: &str, ndim: usize, side: Side) -> Result<TensorTree, String> {
        let mut r = Reader { s: text.as_bytes(), at: 0 };
        if r.next_token().is_none() {
            return Err("Missing BSDF ScatteringData".into());
        }
        let root = r.node(ndim, 0)?;
        if r.next_token().is_some() {
            return Err("Extra characters at end of ScatteringData".into());
        }
        Ok(TensorTree { ndim, side, root, quantum: 1.0 / 256.0, cache: RwLock::new(HashMap::new()) })
    }

    pub fn quantum(&self) -> f64 {
        self.quantum
    }

    pub fn set_quantum(&mut self, q: f64) {
        self.quantum = q;
    }

    /// The least projected solid angle and the largest directional-
    /// hemispherical value (`get_extrema`); sets the quantum.
    pub fn extrema(&mut self) -> (f64, f64) {
        let mut step = self.root.smallest_leaf();
        self.quantum = self.quantum.min(step);
        let min_psa = PI * step * step;
        if step < 0.03125 {
            step = 0.03125;
        }
        let mut max_hemi = 0.0f64;
        if self.ndim == 3 {
            let (mut bmin, mut bmax) = ([0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 1.0, 0.0]);
            while bmin[0] < 0.5 - FTINY {
                bmax[0] = bmin[0] + step;
                max_hemi = max_hemi.max(self.root.average(3, &bmin, &bmax));
                bmin[0] += step;
            }
        } else {
            let (mut bmin, mut bmax) = ([0.0; 4], [0.0, 0.0, 1.0, 1.0]);
            while bmin[0] < 1.0 - FTINY {
                bmax[0] = bmin[0] + step;
                bmin[1] = 0.0;
                while bmin[1] < 1.0 - FTINY {
                    bmax[1] = bmin[1] + step;
                    max_hemi = max_hemi.max(self.root.average(4, &bmin, &bmax));
                    bmin[1] += step;
                }
                bmin[0] += step;
            }
        }
        (min_psa, max_hemi * PI)
    }

    /// Take out the least value as the diffuse part (`subtract_min_Y`):
    /// for isotropic trees only the used half (incident position below ½).
    pub fn subtract_min(&mut self) -> f64 {
        let vmaxmin = (1.5 / PI) as f32;
        let vmin = if self.ndim == 3 {
            match &self.root {
                Node::Branch(k) => [0, 2, 4, 6].iter().map(|&n| k[n].min_value()).fold(vmaxmin, f32::min),
                Node::Grid { log2: 0, values } => values[0],
                Node::Grid { log2, values } => values[..1 << (3 * log2 - 1)].iter().copied().fold(vmaxmin, f32::min),
            }
        } else {
            self.root.min_value()
        };
        if vmin >= vmaxmin || (vmin as f64) <= 0.01 / PI {
            return 0.0;
        }
        self.root.subtract(vmin);
        PI * vmin as f64
    }

    /// The grid position of a pair in normal order (`SDqueryTre`): None
    /// when the pair is not this tree's kind of scattering.
    fn grid_position(&self, inv: Vec3, outv: Vec3) -> Option<[f64; 4]> {
        let (mut i, mut o) = (inv, outv);
        match self.side {
            Side::FrontReflection if o.z < 0.0 || i.z < 0.0 => return None,
            Side::BackReflection if o.z > 0.0 || i.z > 0.0 => return None,
            Side::FrontTransmission => {
                if o.z > 0.0 {
                    if i.z > 0.0 {
                        return None;
                    }
                    std::mem::swap(&mut i, &mut o);
                } else if i.z < 0.0 {
                    return None;
                }
            }
            Side::BackTransmission => {
                if i.z > 0.0 {
                    if o.z > 0.0 {
                        return None;
                    }
                    std::mem::swap(&mut i, &mut o);
                } else if o.z < 0.0 {
                    return None;
                }
            }
            _ => {}
        }
        let mut g = [0.0; 4];
        if self.ndim == 3 {
            let r = spin_z(o, -(-i.y).atan2(-i.x));
            g[0] = (0.5 - FTINY) - 0.5 * (i.x * i.x + i.y * i.y).sqrt();
            (g[1], g[2]) = disk_to_square(r.x, r.y);
        } else {
            (g[0], g[1]) = disk_to_square(-i.x, -i.y);
            (g[2], g[3]) = disk_to_square(o.x, o.y);
        }
        Some(g)
    }

    /// The value for a pair (`SDgetTreBSDF`).
    pub fn eval(&self, inv: Vec3, outv: Vec3) -> Option<f64> {
        let g = self.grid_position(inv, outv)?;
        let (v, hc) = self.root.lookup(&g, self.ndim);
        let mut d = 0.0;
        for i in (0..self.ndim).rev() {
            d += pfrac((2u32 << i) as f64 / (hc[i] + 0.01687)) - 0.5;
        }
        Some((v as f64 * (1.0 + 1e-4 * d)) as f32 as f64)
    }

    /// `SDqueryTreProjSA`.
    pub fn query_psa(&self, psa: &mut [f64; 2], v1: Vec3, v2: Option<Vec3>, q: Query) {
        let (p0, p1) = match v2 {
            Some(w) => {
                let Some(g) = self.grid_position(v1, w) else { return };
                let (_, hc) = self.root.lookup(&g, self.ndim);
                let p = hc[self.ndim] * hc[self.ndim] * PI;
                (p, p)
            }
            None => match self.cdist(v1) {
                Some(cd) => (cd.min_psa(), cd.max_psa),
                None => (0.0, 0.0),
            },
        };
        match q {
            Query::Max => psa[0] = psa[0].max(p1),
            Query::MinMax | Query::Min => {
                if q == Query::MinMax {
                    psa[1] = psa[1].max(p1);
                }
                if p0 > 0.0 && p0 < psa[0] {
                    psa[0] = p0;
                }
            }
        }
    }

    /// The distribution for an incident direction (`SDgetTreCDist`); an
    /// empty one (total 0) for the reverse direction of an isotropic tree.
    pub fn cdist(&self, inv: Vec3) -> Option<Arc<TreeCdist>> {
        let mut mode = self.side;
        match self.side {
            Side::FrontReflection if inv.z < 0.0 => return None,
            Side::BackReflection if inv.z > 0.0 => return None,
            Side::FrontTransmission if inv.z < 0.0 => mode = Side::BackTransmission,
            Side::BackTransmission if inv.z > 0.0 => mode = Side::FrontTransmission,
            _ => {}
        }
        let reverse = mode != self.side;
        let mut c = [0.0; 2];
        let nic = self.ndim - 2;
        if self.ndim == 3 {
            if reverse {
                return Some(Arc::new(TreeCdist { clim: [[0.0; 2]; 2], max_psa: 0.0, side: mode, isotropic: true, total: 0.0, entries: Vec::new() }));
            }
            c[0] = (0.5 - FTINY) - 0.5 * (inv.x * inv.x + inv.y * inv.y).sqrt();
        } else if reverse {
            (c[0], c[1]) = disk_to_square(inv.x, inv.y);
        } else {
            (c[0], c[1]) = disk_to_square(-inv.x, -inv.y);
        }
        for v in c.iter_mut().take(nic) {
            *v = (*v / self.quantum).floor() * self.quantum + 0.5 * self.quantum;
        }
        // A position off the unit square (a grazing direction) has no
        // distribution: Radiance's traversal refuses it.
        if c.iter().take(nic).any(|v| !(0.0..1.0).contains(v)) {
            return None;
        }
        let key = (reverse, (c[0] / self.quantum) as u64, (c[1] / self.quantum) as u64);
        if let Some(cd) = self.cache.read().unwrap_or_else(|p| p.into_inner()).get(&key) {
            return Some(cd.clone());
        }
        let cd = Arc::new(self.make_cdist(c, reverse, mode));
        self.cache.write().unwrap_or_else(|p| p.into_inner()).insert(key, cd.clone());
        Some(cd)
    }

    fn make_cdist(&self, inc: [f64; 2], reverse: bool, mode: Side) -> TreeCdist {
        let nic = self.ndim - 2;
        let mut pos = [0.0; 4];
        let shift = if reverse { 2 } else { 0 };
        pos[shift..nic + shift].copy_from_slice(&inc[..nic]);
        let mask = ((1u32 << nic) - 1) << shift;
        let (mut wmin, mut wmax) = (IW_MAX as u64, 0u64);
        let mut cells: Vec<(u32, u64, f32)> = Vec::new();
        self.root.traverse(self.ndim, &pos, mask, [0.0; 4], 1.0, &mut |val, cmin, csiz| {
            let wid = (csiz * IW_MAX + 0.5) as u64;
            let out = if reverse { [1.0 - cmin[0] - csiz, 1.0 - cmin[1] - csiz] } else { [cmin[nic], cmin[nic + 1]] };
            wmin = wmin.min(wid);
            wmax = wmax.max(wid);
            let corner = [(out[0] * IW_MAX + 0.5) as u64, (out[1] * IW_MAX + 0.5) as u64];
            // The curve enters an aligned square at the start of its run
            // of indices.
            let cells_in = wid * wid;
            let h = hilbert_index_bits(corner, IW_BITS);
            let entry = if cells_in.is_power_of_two() { h & !(cells_in - 1) } else { h };
            cells.push((entry as u32, wid, val));
        });
        cells.sort_by_key(|c| c.0);
        let scale = wmin as f64 / IW_MAX;
        let mut clim = [[0.0; 2]; 2];
        for i in 0..nic {
            clim[i][0] = (pos[i + shift] / scale).floor() * scale;
            clim[i][1] = clim[i][0] + scale;
        }
        if nic == 1 {
            clim[1] = clim[0];
        }
        let m = wmax as f64 / IW_MAX;
        let max_psa = m * m * PI;
        let mut total = 1e-20;
        for c in &cells {
            total += c.2 as f64 * (c.1 * c.1) as f64;
        }
        let cscale = CUML_MAX as f64 / total;
        let mut sum = 0.0;
        let mut entries = Vec::with_capacity(cells.len() + 1);
        for c in &cells {
            entries.push((c.0, (cscale * sum + 0.5) as u32));
            sum += c.2 as f64 * (c.1 * c.1) as f64;
        }
        entries.push((u32::MAX, CUML_MAX));
        TreeCdist { clim, max_psa, side: mode, isotropic: nic == 1, total: total * PI / IW_MAX / IW_MAX, entries }
    }

    /// A direction drawn from a distribution by `x` (`SDsampTreCDist`),
    /// for incident `inv`.
    pub fn sample(&self, cd: &TreeCdist, inv: Vec3, x: f64) -> Option<Vec3> {
        let front_ok = matches!(cd.side, Side::FrontReflection | Side::FrontTransmission);
        if (inv.z > 0.0) != front_ok || cd.entries.len() < 2 {
            return None;
        }
        let target = (x * CUML_MAX as f64) as u32;
        let (mut lo, mut hi) = (0usize, cd.entries.len() - 1);
        loop {
            let mid = (lo + hi) >> 1;
            if mid == lo {
                break;
            }
            if target >= cd.entries[mid].1 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let span = cd.entries[hi].1.wrapping_sub(cd.entries[lo].1) as f64;
        let t = (x * CUML_MAX as f64 - cd.entries[lo].1 as f64) / span;
        let h = (t * cd.entries[hi].0 as f64 + (1.0 - t) * cd.entries[lo].0 as f64) * (1u64 << 32) as f64;
        let cell = hilbert_cell_bits(h as u64, 32);
        let scale = 1.0 / (1u64 << 32) as f64;
        let (gx, gy) = square_to_disk((cell[0] as f64 + 0.5) * scale, (cell[1] as f64 + 0.5) * scale);
        let z2 = 1.0 - gx * gx - gy * gy;
        let mut z = (z2 * f64::from(u8::from(z2 > 0.0))).sqrt();
        if matches!(cd.side, Side::BackReflection | Side::FrontTransmission) {
            z = -z;
        }
        let g = Vec3::new(gx, gy, z);
        Some(if cd.isotropic { spin_z(g, (-inv.y).atan2(-inv.x)) } else { g })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3-D tree: a branch whose children are one value each except the
    /// first, a 2×2×2 grid.
    fn tree() -> TensorTree {
        let text = "{ { 1 2 3 4 5 6 7 8 } {0.2} {0.2} {0.2} {0.2} {0.2} {0.2} {0.2} }";
        TensorTree::parse(text, 3, Side::FrontReflection).unwrap()
    }

    #[test]
    fn parse_builds_branches_and_grids() {
        let t = tree();
        let Node::Branch(k) = &t.root else { panic!() };
        assert_eq!(k.len(), 8);
        assert_eq!(k[0], Node::Grid { log2: 1, values: vec![1., 2., 3., 4., 5., 6., 7., 8.] });
        assert_eq!(t.root.smallest_leaf(), 0.25);
        for bad in ["", "{ 1 2 3 }", "{ 1 2 3 4 5 6 7 8", "{ 1 } x", "{ {1} }", "{ 1 2 a 4 5 6 7 8 }"] {
            assert!(TensorTree::parse(bad, 3, Side::FrontReflection).is_err(), "{bad:?}");
        }
        let deep = "{".repeat(100) + &"}".repeat(100);
        assert!(TensorTree::parse(&deep, 3, Side::FrontReflection).is_err());
    }

    #[test]
    fn lookup_finds_cells() {
        let t = tree();
        // First child's grid: the index has dimension 0 most significant.
        let (v, hc) = t.root.lookup(&[0.3, 0.1, 0.3], 3);
        assert_eq!(v, 6.0);
        assert_eq!(hc[..4], [0.25, 0.0, 0.25, 0.25]);
        let (v, hc) = t.root.lookup(&[0.7, 0.1, 0.1], 3);
        assert_eq!(v, 0.2);
        assert_eq!(hc[..4], [0.5, 0.0, 0.0, 0.5]);
    }

    #[test]
    fn traversal_visits_a_slice() {
        let t = tree();
        let mut seen = Vec::new();
        t.root.traverse(3, &[0.3, 0.0, 0.0, 0.0], 1, [0.0; 4], 1.0, &mut |v, c, s| seen.push((v, c[1], c[2], s)));
        // The slice at x = 0.3: four cells of the grid (values 5-8) and the
        // three half-size children with x below ½ besides the first.
        assert_eq!(seen.len(), 7);
        let area: f64 = seen.iter().map(|s| s.3 * s.3).sum();
        assert!((area - 1.0).abs() < 1e-12);
        assert!(seen.iter().any(|s| s.0 == 8.0));
    }

    #[test]
    fn averages_and_minimum() {
        let mut t = tree();
        let avg = t.root.average(3, &[0.0; 4], &[0.5, 0.5, 0.5, 0.0]);
        assert!((avg - 4.5).abs() < 1e-12);
        let (min_psa, _) = t.extrema();
        assert!((min_psa - PI / 16.0).abs() < 1e-15);
        let d = t.subtract_min();
        assert!((d - 0.2 * PI).abs() < 1e-6);
        // At or above 1.5/π the least value is not taken out.
        let mut u = TensorTree::parse("{ 0.5 }", 3, Side::FrontReflection).unwrap();
        assert_eq!(u.subtract_min(), 0.0);
        assert_eq!(t.root.min_value(), 0.0);
    }

    #[test]
    fn distribution_samples_land_in_the_front() {
        let t = tree();
        let inv = Vec3::new(0.2, 0.1, 0.97).normalize();
        let cd = t.cdist(inv).unwrap();
        assert!(cd.total > 0.0);
        for k in 0..50 {
            let d = t.sample(&cd, inv, (k as f64 + 0.5) / 50.0).unwrap();
            assert!(d.z >= 0.0 && (d.length() - 1.0).abs() < 1e-9);
        }
    }
}
