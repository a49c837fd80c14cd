//! `rootray completions SHELL`: the shell's completion script for every
//! subcommand and option, generated from the command's own definition.

use clap::CommandFactory;

use super::{Cli, CliError};

#[derive(clap::Args, Debug, Clone)]
#[command(after_help = "Install, for example:\n  \
    rootray completions bash > ~/.local/share/bash-completion/completions/rootray\n  \
    rootray completions zsh > ~/.zfunc/_rootray\n  \
    rootray completions fish > ~/.config/fish/completions/rootray.fish")]
pub struct CompletionsArgs {
    /// The shell to complete in.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

pub fn run(args: &CompletionsArgs) -> Result<(), CliError> {
    let mut cmd = Cli::command();
    let mut out = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "rootray", &mut out);
    use std::io::Write;
    std::io::stdout()
        .lock()
        .write_all(&out)
        .map_err(|e| CliError::Io(e.to_string()))
}
