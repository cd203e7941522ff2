//! Builds each FMU in release mode and packs it (with fmu-pack):
//! modelDescription.xml generated from the model's variable table, the cdylib as
//! binaries/linux64/<modelIdentifier>.so, and documentation/index.html.

use ailc_controller::Controller;
use fmi2_export::variables::Kind;
use fmi2_export::xml::{escape, model_description, real};
use fmi2_export::Model;
use rigid_flex_manipulator::Plant;
use std::path::PathBuf;

/// One FMU of the project: its model type, the crate that builds it, and its prose.
struct FmuCrate {
    package: &'static str,
    xml: fn() -> String,
    documentation: fn() -> String,
    identifier: &'static str,
}

fn fmus() -> Vec<FmuCrate> {
    vec![
        FmuCrate {
            package: "rigid-flex-manipulator",
            xml: model_description::<Plant>,
            documentation: || documentation::<Plant>(rigid_flex_manipulator::DOCUMENTATION),
            identifier: Plant::INFO.model_identifier,
        },
        FmuCrate {
            package: "ailc-controller",
            xml: model_description::<Controller>,
            documentation: || documentation::<Controller>(ailc_controller::DOCUMENTATION),
            identifier: Controller::INFO.model_identifier,
        },
    ]
}

/// Builds every FMU crate in release mode and packs target/fmu/<id>.fmu.
pub fn build_fmus() -> Result<Vec<PathBuf>, String> {
    let fmus = fmus();
    let mut args = vec!["build", "--release"];
    for f in &fmus {
        args.extend(["-p", f.package]);
    }
    crate::run(&crate::cargo(), &args)?;
    let out_dir = crate::root().join("target/fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let mut written = Vec::new();
    for f in &fmus {
        let library = crate::root().join(format!("target/release/lib{}.so", f.package.replace('-', "_")));
        let binary = std::fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
        let path = out_dir.join(format!("{}.fmu", f.identifier));
        let (model_description, documentation) = ((f.xml)(), (f.documentation)());
        let contents = fmu_pack::Contents {
            model_identifier: f.identifier,
            model_description: &model_description,
            binary: &binary,
            documentation: &documentation,
        };
        fmu_pack::write_fmu(&path, &contents)?;
        eprintln!("xtask: wrote {}", path.display());
        written.push(path);
    }
    Ok(written)
}

/// Refreshes modelDescription/<id>.xml, the shipped copies a test compares against.
pub fn write_shipped_xml() -> Result<(), String> {
    for f in fmus() {
        let path = crate::root().join(format!("modelDescription/{}.xml", f.identifier));
        std::fs::write(&path, (f.xml)()).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("xtask: wrote {}", path.display());
    }
    Ok(())
}

/// documentation/index.html: the model's prose, then every variable from the table.
fn documentation<M: Model>(prose: &str) -> String {
    let info = &M::INFO;
    let mut rows = String::new();
    for (vr, v) in M::variables().iter().enumerate() {
        let (start, unit, range) = match &v.kind {
            Kind::Real { start, unit, min, max, .. } => (
                start.map(real).unwrap_or_default(),
                unit.unwrap_or("").to_string(),
                range(min.map(real), max.map(real)),
            ),
            Kind::Integer { start, min, max, .. } => (
                start.map(|s| s.to_string()).unwrap_or_default(),
                String::new(),
                range(min.map(|m| m.to_string()), max.map(|m| m.to_string())),
            ),
            Kind::Boolean { start, .. } => {
                (start.map(|s| s.to_string()).unwrap_or_default(), String::new(), String::new())
            }
            Kind::String { start, .. } => {
                (start.map(|s| format!("\"{s}\"")).unwrap_or_default(), String::new(), String::new())
            }
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{vr}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.causality.xml(),
            v.variability.xml(),
            v.type_name(),
            escape(&start),
            escape(&unit),
            escape(&range),
            escape(v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}td,th{{padding:2px 8px;text-align:left}}\
         tr:nth-child(even){{background:#f3f3f3}}</style></head><body>\n<h1>{name}</h1>\n<p>{description}</p>\n{prose}\n\
         <h2>Variables</h2>\n<table>\n<tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th>\
         <th>type</th><th>start</th><th>unit</th><th>range</th><th>description</th></tr>\n{rows}</table>\n</body></html>\n",
        name = escape(info.model_name),
        description = escape(info.description),
    )
}

fn range(min: Option<String>, max: Option<String>) -> String {
    match (min, max) {
        (None, None) => String::new(),
        (min, max) => format!("[{}, {}]", min.unwrap_or("-inf".into()), max.unwrap_or("inf".into())),
    }
}
