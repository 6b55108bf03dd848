//! Radiance-style command-line scanning shared by rtrace and rpict
//! (`rtrace-rpict-cli.md` §1–§2).

pub mod args;
pub mod colour;
pub mod defaults;
pub mod expand;
pub mod render_options;
pub mod scan;

pub use args::command_line_error;
pub use expand::expand_at;
pub use render_options::parse_render_option;
