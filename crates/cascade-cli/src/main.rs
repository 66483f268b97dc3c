//! `cascade`: the command-line shell over the cascade library (the commands live in the
//! `cascade_cli` library beside this file).

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    cascade_cli::main_with(args)
}
