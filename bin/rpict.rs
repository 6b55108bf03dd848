//! rpict: render a Radiance picture of an octree.

use radiance::rpict::RpictSetup;
use radiance::rtrace::Opened;
use radiance::Result;

/// Open the octree (standard input when none is named) and prepare the renderer.
fn open(setup: &RpictSetup) -> Result<Opened> {
    let octree = setup.octree.as_deref().unwrap_or("-");
    let renderer = radiance::render::open_tracer(octree, &setup.options.render)?;
    let octree_header = renderer.scene.header.clone();
    Ok(Opened { tracer: Box::new(renderer), octree_header })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    radiance::error::set_progname(args.first().map(String::as_str).unwrap_or("rpict"));
    // Real rpict reports its progress after a fatal error (its quit).
    radiance::error::exit_with_then(radiance::rpict::run(args, open), radiance::rpict::progress::report_after_error);
}
