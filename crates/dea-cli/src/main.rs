//! The `dea` command. See `dea --help`.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // An interrupted write leaves no temporary file behind.
    if let Err(e) = dea_scene::files::remove_temporaries_on_signal() {
        eprintln!("dea: cannot install the signal handler: {e}");
    }
    dea_cli::sequential_dense_algebra();
    let cli = dea_cli::Cli::parse();
    ExitCode::from(dea_cli::main_with(&cli))
}
