//! `rootray man [-o DIR]`: the manual page (roff) generated from the
//! command's own definition: on stdout the page of `rootray` (its
//! subcommands listed), or into DIR a page per subcommand as well
//! (`rootray.1`, `rootray-render.1`, `rootray-bench-roots.1`, ...).

use std::io::Write;
use std::path::PathBuf;

use clap::CommandFactory;

use super::{Cli, CliError};

#[derive(clap::Args, Debug, Clone)]
#[command(after_help = "Examples:\n  rootray man | man -l -\n  rootray man -o target/man")]
pub struct ManArgs {
    /// Write rootray.1 and one page per subcommand into this directory
    /// (created if missing) instead of rootray.1 to stdout.
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
}

pub fn run(args: &ManArgs) -> Result<(), CliError> {
    let cmd = Cli::command();
    match &args.output {
        Some(dir) => {
            let io = |e: std::io::Error| CliError::Io(format!("{}: {e}", dir.display()));
            std::fs::create_dir_all(dir).map_err(io)?;
            clap_mangen::generate_to(cmd, dir).map_err(io)
        }
        None => {
            let mut page = Vec::new();
            clap_mangen::Man::new(cmd)
                .render(&mut page)
                .map_err(|e| CliError::Io(e.to_string()))?;
            std::io::stdout()
                .lock()
                .write_all(&page)
                .map_err(|e| CliError::Io(e.to_string()))
        }
    }
}
