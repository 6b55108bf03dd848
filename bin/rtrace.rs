//! rtrace: trace rays given on standard input through an octree.

use radiance::rtrace::{Opened, RtraceSetup};
use radiance::Result;

/// Open the octree (ours or real oconv's) and prepare the renderer. It
/// lives for the rest of the process, so a signal can still save its
/// ambient records.
fn open(setup: &RtraceSetup) -> Result<Opened> {
    let renderer = radiance::render::open_tracer(&setup.octree, &setup.options.render)?;
    let renderer: &'static radiance::render::Renderer = Box::leak(Box::new(renderer));
    radiance::render::renderer::save_on_signal(renderer)?;
    let octree_header = renderer.scene.header.clone();
    Ok(Opened { tracer: Box::new(renderer), octree_header })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    radiance::error::set_progname(args.first().map(String::as_str).unwrap_or("rtrace"));
    radiance::error::exit_with(radiance::rtrace::run(args, open));
}
