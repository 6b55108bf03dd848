//! BSDF data read from XML files (LBNL's WINDOW format), as Radiance 6's
//! BSDF library holds it (bsdf.h's `SDData`): for each of front and back
//! reflection and transmission a Lambertian part and a non-diffuse
//! distribution, here Klems matrices (full, half, quarter or a file's own
//! basis). Tensor trees and colour (CIE-X/Z) data are refused by name.
//!
//! - [`xml`]: the XML document and the numbers in it;
//! - [`klems_basis`], [`klems`]: angle bases and matrices;
//! - [`load`]: a file to a [`Bsdf`], found on RAYPATH, read once a process;
//! - [`query`]: evaluation and sampling (`SDevalBSDF`, `SDsizeBSDF`,
//!   `SDdirectHemi`, `SDsampComponent`, `SDsampBSDF`) and the local frame.
//!
//! Vectors are in the BSDF's frame: z along the surface normal (front),
//! y up; both vectors of a pair point away from the surface.

pub mod disk;
pub mod klems;
pub mod klems_basis;
pub mod load;
pub mod query;
pub mod sample;
pub mod tensor_tree;
pub mod xml;

pub use load::{load_cached, load_file, parse_bsdf};
pub use query::{Frame, SampleFlags};

use klems::KlemsMatrix;

/// Which projected-solid-angle extrema a size query wants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Query {
    Min,
    Max,
    MinMax,
}

/// One non-diffuse component of a distribution.
#[derive(Clone, Debug, PartialEq)]
pub enum Component {
    Klems(KlemsMatrix),
    Tree(tensor_tree::TensorTree),
}

/// A distribution (reflection or transmission on one side): its
/// components, the least projected solid angle it resolves and its
/// largest directional-hemispherical value less the diffuse part.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution {
    pub comps: Vec<Component>,
    pub min_proj_sa: f64,
    pub max_hemi: f64,
}

/// A BSDF: the four distributions (front is the side the surface normal
/// points to) and their Lambertian parts (hemispherical values, CIE Y).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bsdf {
    /// The file's name as the material gave it.
    pub name: String,
    pub rf: Option<Distribution>,
    pub rb: Option<Distribution>,
    pub tf: Option<Distribution>,
    pub tb: Option<Distribution>,
    pub r_lamb_front: f64,
    pub r_lamb_back: f64,
    pub t_lamb_front: f64,
    pub t_lamb_back: f64,
}

impl Bsdf {
    /// The transmission distribution seen from the front (`tf`, else `tb`
    /// by reciprocity) or from the back.
    pub fn transmission(&self, front: bool) -> Option<&Distribution> {
        if front { self.tf.as_ref().or(self.tb.as_ref()) } else { self.tb.as_ref().or(self.tf.as_ref()) }
    }

    pub fn reflection(&self, front: bool) -> Option<&Distribution> {
        if front { self.rf.as_ref() } else { self.rb.as_ref() }
    }

    pub fn transmits(&self) -> bool {
        self.tf.is_some() || self.tb.is_some()
    }
}
