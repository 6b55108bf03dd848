//! mkpmap: make photon maps for an octree.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    radiance::error::set_progname(args.first().map(String::as_str).unwrap_or("mkpmap"));
    let result = radiance::mkpmap::run(&args).map(|text| {
        if let Some(t) = text {
            print!("{t}");
        }
    });
    radiance::error::exit_with(result);
}
