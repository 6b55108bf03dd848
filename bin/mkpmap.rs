//! mkpmap: make photon maps for an octree.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // Real mkpmap's messages name no program.
    radiance::error::set_progname("");
    let result = radiance::mkpmap::run(&args).map(|text| {
        if let Some(t) = text {
            print!("{t}");
        }
    });
    radiance::error::exit_with(result);
}
