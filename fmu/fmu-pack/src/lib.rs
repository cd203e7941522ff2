//! Packs an FMU archive as FMI 2.0 §2.3 and FMI 3.0 §2.5 lay it out. The release build (xtask) and
//! the tests that pack freshly built libraries both use it, so what the tests load
//! is packed exactly as what ships.

use std::io::Write;
use std::path::Path;

/// What goes into one archive.
pub struct Contents<'a> {
    pub model_identifier: &'a str,
    pub model_description: &'a str,
    /// The Linux shared library, stored as binaries/<platform>/<modelIdentifier>.so.
    pub binary: &'a [u8],
    /// [`FMI2_LINUX`] or [`FMI3_LINUX`]: the versions name the platform differently.
    pub platform: &'a str,
    /// documentation/index.html.
    pub documentation: &'a str,
}

/// FMI 2.0's name for 64-bit Linux.
pub const FMI2_LINUX: &str = "linux64";
/// FMI 3.0's platform tuple for 64-bit Linux on x86.
pub const FMI3_LINUX: &str = "x86_64-linux";

/// Writes the archive aside and renames it into place, so a failed pack never
/// leaves half a file. Entries carry a fixed date, so the same contents give the
/// same bytes.
pub fn write_fmu(path: &Path, contents: &Contents) -> Result<(), String> {
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), contents.model_description.as_bytes()),
        (format!("binaries/{}/{}.so", contents.platform, contents.model_identifier), contents.binary),
        ("documentation/index.html".into(), contents.documentation.as_bytes()),
    ];
    write_archive(path, &entries)
}

/// A zip archive of `entries` (name, bytes), deflated, dated 1980-01-01 so the same
/// entries give the same bytes, written aside and renamed into place. FMUs and SSPs
/// (whose rules, SSP 2.0 §3, are the same: stored or deflated, no encryption) use it.
pub fn write_archive(path: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    let partial = path.with_extension("partial");
    let file = std::fs::File::create(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, path).map_err(|e| format!("{}: {e}", path.display()))
}
