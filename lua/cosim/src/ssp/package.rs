//! Where an SSP's files are: an `.ssp` archive (extracted by the FMU archives' rules:
//! no `..`, no absolute names, no links, an expansion budget), an unpacked folder, or a
//! bare `.ssd`; which SSD (the default or a variant); and each relative URI the SSD
//! names, which must stay inside the package.

use fmi_import::archive::{extract, Extracted};
use fmi_import::{Error, Result};
use std::path::{Component, Path, PathBuf};

pub struct Package {
    /// The package's root folder (every file the SSD names lies under it).
    root: PathBuf,
    /// The SSD to read.
    pub ssd: PathBuf,
    /// The archive, for naming the files inside it in messages.
    archive: Option<PathBuf>,
    /// Kept so the extracted archive lives while the package is read.
    _extracted: Option<Extracted>,
}

const DEFAULT_SSD: &str = "SystemStructure.ssd";

impl Package {
    pub fn open(path: &Path, variant: Option<&str>) -> Result<Package> {
        let fail = |what: String| Error::new(format!("{}: {what}", path.display()));
        let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot open: {e}")))?;
        let (root, extracted, bare) = if meta.is_dir() {
            (path.to_path_buf(), None, None)
        } else if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssd")) {
            let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            (dir.to_path_buf(), None, Some(path.to_path_buf()))
        } else {
            let extracted = extract(path)?;
            (extracted.root().to_path_buf(), Some(extracted), None)
        };
        let root = root.canonicalize().map_err(|e| fail(format!("cannot open: {e}")))?;
        let ssd = match (bare, variant) {
            (Some(ssd), None) => ssd.canonicalize().map_err(|e| fail(format!("cannot open: {e}")))?,
            (Some(_), Some(v)) => return Err(fail(format!("a bare .ssd has no variants (asked for '{v}')"))),
            (None, None) => root.join(DEFAULT_SSD),
            (None, Some(v)) => variant_ssd(&root, v).map_err(fail)?,
        };
        if !ssd.is_file() {
            return Err(fail(format!("there is no {}", ssd.strip_prefix(&root).unwrap_or(&ssd).display())));
        }
        let archive = extracted.as_ref().map(|_| path.to_path_buf());
        Ok(Package { root, ssd, archive, _extracted: extracted })
    }

    /// A file of the package as messages name it: inside an archive by the archive's
    /// name and the entry ("x.ssp/resources/p.ssv"), not the folder it was extracted to.
    pub fn shown(&self, file: &Path) -> String {
        match (&self.archive, file.strip_prefix(&self.root)) {
            (Some(archive), Ok(entry)) => format!("{}/{}", archive.display(), entry.display()),
            _ => file.display().to_string(),
        }
    }

    /// The folder relative URIs in the SSD resolve against.
    pub fn ssd_dir(&self) -> PathBuf {
        self.ssd.parent().map(Path::to_path_buf).unwrap_or_else(|| self.root.clone())
    }

    /// A relative URI in the package (RFC 3986 path, %-escapes decoded). Refused: a
    /// scheme (`file:`, `http:`), an absolute path, a fragment (an SSD's own system),
    /// anything that leads outside the package (through `..` or a link).
    pub fn resolve(&self, base: &Path, uri: &str) -> std::result::Result<PathBuf, String> {
        let scheme = uri.split_once(':').is_some_and(|(s, _)| !s.contains('/') && !s.is_empty());
        if scheme || uri.starts_with('/') || uri.starts_with('\\') {
            return Err(format!(
                "source \"{uri}\" is not a relative URI inside the package (cosim reads nothing outside it)"
            ));
        }
        if uri.contains('#') || uri.contains('?') {
            return Err(format!("source \"{uri}\": fragments and queries are not supported"));
        }
        if uri.is_empty() {
            return Err("an empty source".into());
        }
        let decoded = percent_decode(uri).ok_or_else(|| format!("source \"{uri}\" has a malformed %-escape"))?;
        let relative = Path::new(&decoded);
        if relative.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir | Component::ParentDir))
        {
            return Err(format!("source \"{uri}\" is not a relative path"));
        }
        let joined = base.join(relative);
        let outside = || format!("source \"{uri}\" leads outside the package");
        let real = joined.canonicalize().map_err(|e| match lexically_inside(&self.root, &joined) {
            true => format!("source \"{uri}\": {} ({e})", self.shown(&joined)),
            false => outside(),
        })?;
        if !real.starts_with(&self.root) {
            return Err(outside());
        }
        Ok(real)
    }
}

/// Whether `path`, with `..` taken literally, stays under `root`.
fn lexically_inside(root: &Path, path: &Path) -> bool {
    let mut parts: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                parts.pop();
            }
            Component::CurDir => {}
            other => parts.push(other),
        }
    }
    parts.iter().collect::<PathBuf>().starts_with(root)
}

fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// A variant: "VarA", "VarA.ssd", or the name attribute of a root-level SSD.
fn variant_ssd(root: &Path, variant: &str) -> std::result::Result<PathBuf, String> {
    let file = if variant.ends_with(".ssd") { variant.to_string() } else { format!("{variant}.ssd") };
    if !file.contains(['/', '\\']) && root.join(&file).is_file() {
        return Ok(root.join(file));
    }
    let mut names = Vec::new();
    for entry in std::fs::read_dir(root).map_err(|e| e.to_string())?.flatten() {
        let path = entry.path();
        if path.extension().is_none_or(|e| e != "ssd") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        if let Ok(ssd) = super::files::read_ssd(&text) {
            if ssd.name == variant {
                return Ok(path);
            }
            names.push(format!("{} ({})", path.file_name().unwrap_or_default().to_string_lossy(), ssd.name));
        }
    }
    names.sort();
    Err(format!("no variant '{variant}': the package has {}", names.join(", ")))
}
