//! Prints the default robot's settings as TOML (what `dany config` prints):
//! `cargo run -p dany-sim --example config`.

fn main() {
    print!("{}", dany_sim::config::Config::default().to_toml());
}
