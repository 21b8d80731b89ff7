//! The `wangnoise` command; everything it does is in the library's [`wangnoise_cli::run`].

fn main() -> std::process::ExitCode {
    wangnoise_cli::run(std::env::args_os())
}
