// The FMI logger is variadic; stable Rust cannot define a variadic function, so a
// few lines of C format the message and hand it to Rust.
fn main() {
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new().file("c/logger.c").warnings(true).compile("fmi2_logger_shim");
}
