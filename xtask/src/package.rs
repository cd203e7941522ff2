//! Builds each FMU in release mode and packs it (with fmu-pack) twice, as FMI 2.0
//! (target/fmu/<id>.fmu) and as FMI 3.0 (target/fmu/fmi3/<id>.fmu): each archive
//! holds its version's modelDescription.xml generated from the model's variable
//! table, the one cdylib (it exports the functions of both versions) under the
//! version's platform name, and documentation/index.html.

use ailc_controller::Controller;
use fmi_export::fmi2::xml::{escape, model_description, real};
use fmi_export::fmi3::xml::model_description as model_description_3;
use fmi_export::variables::Kind;
use fmi_export::Model;
use rigid_flex_manipulator::Plant;
use std::path::PathBuf;

/// One FMU of the project: its model type, the crate that builds it, and its prose.
struct FmuCrate {
    package: &'static str,
    xml: fn() -> String,
    xml3: fn() -> String,
    documentation: fn() -> String,
    identifier: &'static str,
}

fn fmus() -> Vec<FmuCrate> {
    vec![
        FmuCrate {
            package: "rigid-flex-manipulator",
            xml: model_description::<Plant>,
            xml3: model_description_3::<Plant>,
            documentation: || documentation::<Plant>(rigid_flex_manipulator::DOCUMENTATION),
            identifier: Plant::INFO.model_identifier,
        },
        FmuCrate {
            package: "ailc-controller",
            xml: model_description::<Controller>,
            xml3: model_description_3::<Controller>,
            documentation: || documentation::<Controller>(ailc_controller::DOCUMENTATION),
            identifier: Controller::INFO.model_identifier,
        },
    ]
}

/// The FMI versions the FMUs ship as: where the archives and shipped XML go, the
/// platform folder name, and the table's modelDescription in that version.
fn versions(f: &FmuCrate) -> [(&'static str, &'static str, String); 2] {
    [("", fmu_pack::FMI2_LINUX, (f.xml)()), ("fmi3/", fmu_pack::FMI3_LINUX, (f.xml3)())]
}

/// Builds every FMU crate in release mode and packs target/fmu/<id>.fmu (FMI 2.0)
/// and target/fmu/fmi3/<id>.fmu (FMI 3.0).
pub fn build_fmus() -> Result<Vec<PathBuf>, String> {
    let fmus = fmus();
    let mut args = vec!["build", "--release"];
    for f in &fmus {
        args.extend(["-p", f.package]);
    }
    crate::run(&crate::cargo(), &args)?;
    let mut written = Vec::new();
    for f in &fmus {
        let library = crate::root().join(format!("target/release/lib{}.so", f.package.replace('-', "_")));
        let binary = std::fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
        let documentation = (f.documentation)();
        for (folder, platform, model_description) in versions(f) {
            let out_dir = crate::root().join("target/fmu").join(folder);
            std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
            let path = out_dir.join(format!("{}.fmu", f.identifier));
            let contents = fmu_pack::Contents {
                model_identifier: f.identifier,
                model_description: &model_description,
                binary: &binary,
                platform,
                documentation: &documentation,
            };
            fmu_pack::write_fmu(&path, &contents)?;
            eprintln!("xtask: wrote {}", path.display());
            written.push(path);
        }
    }
    Ok(written)
}

/// Refreshes modelDescription/<id>.xml and modelDescription/fmi3/<id>.xml, the
/// shipped copies a test compares against, and the variable tables of
/// docs/interface.md.
pub fn write_shipped_xml() -> Result<(), String> {
    for f in fmus() {
        for (folder, _, model_description) in versions(&f) {
            let path = crate::root().join(format!("modelDescription/{folder}{}.xml", f.identifier));
            std::fs::create_dir_all(path.parent().expect("a folder"))
                .map_err(|e| format!("{}: {e}", path.display()))?;
            std::fs::write(&path, model_description).map_err(|e| format!("{}: {e}", path.display()))?;
            eprintln!("xtask: wrote {}", path.display());
        }
    }
    write_interface_page()
}

/// One variable of a model's table as the documents show it.
struct Row {
    name: &'static str,
    value_reference: usize,
    causality: &'static str,
    variability: &'static str,
    type_name: &'static str,
    start: String,
    unit: String,
    range: String,
    description: &'static str,
}

/// Every variable of the model's table, in value-reference order.
fn rows<M: Model>() -> Vec<Row> {
    M::variables()
        .iter()
        .enumerate()
        .map(|(value_reference, v)| {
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
            Row {
                name: v.name,
                value_reference,
                causality: v.causality.xml(),
                variability: v.variability.xml(),
                type_name: v.type_name(),
                start,
                unit,
                range,
                description: v.description,
            }
        })
        .collect()
}

/// documentation/index.html: the model's prose, then every variable from the table.
fn documentation<M: Model>(prose: &str) -> String {
    let info = &M::INFO;
    let mut rows = String::new();
    for r in self::rows::<M>() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(r.name),
            r.value_reference,
            r.causality,
            r.variability,
            r.type_name,
            escape(&r.start),
            escape(&r.unit),
            escape(&r.range),
            escape(r.description)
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

/// The markdown table of a model's variables for docs/interface.md.
fn interface_table<M: Model>() -> String {
    let cell = |text: &str| text.replace('|', "\\|").replace('\n', " ");
    let mut table = String::from(
        "| name | vr | causality | variability | type | default | unit | range | meaning |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows::<M>() {
        table.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.name,
            r.value_reference,
            r.causality,
            r.variability,
            r.type_name,
            cell(&r.start),
            cell(&r.unit),
            cell(&r.range),
            cell(r.description)
        ));
    }
    table
}

/// The interface page's path.
fn interface_page() -> PathBuf {
    crate::root().join("docs/interface.md")
}

/// docs/interface.md with each FMU's table put between its markers
/// (`<!-- variables: ID -->` … `<!-- end of variables: ID -->`); the prose around them
/// is kept as written.
pub fn interface_document(written: &str) -> Result<String, String> {
    let mut page = written.to_string();
    for (identifier, table) in [
        (Plant::INFO.model_identifier, interface_table::<Plant>()),
        (Controller::INFO.model_identifier, interface_table::<Controller>()),
    ] {
        let (begin, end) =
            (format!("<!-- variables: {identifier} -->\n"), format!("<!-- end of variables: {identifier} -->"));
        let from =
            page.find(&begin).ok_or_else(|| format!("docs/interface.md lacks the marker {begin}"))? + begin.len();
        let to = from + page[from..].find(&end).ok_or_else(|| format!("docs/interface.md lacks the marker {end}"))?;
        page.replace_range(from..to, &table);
    }
    Ok(page)
}

/// Rewrites the generated tables of docs/interface.md from the variable tables.
pub fn write_interface_page() -> Result<(), String> {
    let path = interface_page();
    let written = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    std::fs::write(&path, interface_document(&written)?).map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("xtask: wrote {}", path.display());
    Ok(())
}

fn range(min: Option<String>, max: Option<String>) -> String {
    match (min, max) {
        (None, None) => String::new(),
        (min, max) => format!("[{}, {}]", min.unwrap_or("-inf".into()), max.unwrap_or("inf".into())),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_interface_page_s_tables_are_the_variable_tables() {
        let written = std::fs::read_to_string(super::interface_page()).unwrap();
        let fresh = super::interface_document(&written).unwrap();
        assert!(fresh == written, "docs/interface.md is stale: run `cargo xtask xml`");
    }
}
