//! rtrace: trace rays given on standard input through an octree.

use radiance::render::RenderOptions;
use radiance::rtrace::{Opened, RtraceSetup};
use radiance::{Error, Result};

/// Open the octree and build the renderer. The lead replaces this at merge
/// with `radiance::render::open_tracer(octree_path, options)` (and the
/// octree reader's header lines).
fn open_tracer_placeholder(_octree_path: &str, _options: &RenderOptions) -> Result<Opened> {
    Err(Error::unsupported("rendering is not built yet"))
}

fn open(setup: &RtraceSetup) -> Result<Opened> {
    open_tracer_placeholder(&setup.octree, &setup.options.render)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    radiance::error::set_progname(args.first().map(String::as_str).unwrap_or("rtrace"));
    radiance::error::exit_with(radiance::rtrace::run(args, open));
}
