//! `cb3a fom ...`: validate FOM modules and print what they hold.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Subcommand;

use super::CliError;

#[derive(Debug, Subcommand)]
pub enum FomCommand {
    /// Validate FOM modules (merged with the standard MIM) and print a summary.
    Check {
        /// FOM module files (XML of any OMT dialect, or HLA 1.3 .fed), merged in this order.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Generate typed Rust (structs with HLA encoding) from FOM modules.
    Gen {
        /// FOM module files, merged in this order after the standard MIM.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output file; standard output when absent.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Leave FOM semantics out of the generated docs.
        #[arg(long)]
        no_docs: bool,
        /// Instead of Rust, print the CMU IPC message of every class: a C header with
        /// each message's name and format string and a struct matching it.
        #[arg(long)]
        ipc: bool,
    },
}

pub fn run(cmd: FomCommand) -> Result<ExitCode, CliError> {
    match cmd {
        FomCommand::Check { files } => {
            let model = cb3a_fom::load_modules(&files)?;
            for w in &model.warnings {
                eprintln!("warning: {w}");
            }
            write_stdout(&summary(&model))?;
            Ok(ExitCode::SUCCESS)
        }
        FomCommand::Gen { files, output, ipc: true, .. } => {
            let model = cb3a_fom::load_modules(&files)?;
            let schema = cb3a_codegen::ipc::schema(&model);
            for (class, why) in &schema.skipped {
                eprintln!("note: {class} has no IPC message: {why}");
            }
            let guard = files
                .first()
                .and_then(|f| f.file_stem())
                .map(|s| cb3a_codegen::ipc::c_ident(&s.to_string_lossy()).to_ascii_uppercase())
                .unwrap_or_else(|| "FOM".into());
            let header = cb3a_codegen::ipc::c_header(&schema, &format!("{guard}_IPC_H"));
            match output {
                Some(path) => std::fs::write(&path, header)
                    .map_err(|e| CliError::Other(format!("{}: cannot write: {e}", path.display())))?,
                None => print!("{header}"),
            }
            Ok(ExitCode::SUCCESS)
        }
        FomCommand::Gen { files, output, no_docs, ipc: false } => {
            let model = cb3a_fom::load_modules(&files)?;
            for w in &model.warnings {
                eprintln!("warning: {w}");
            }
            let opts = cb3a_codegen::Options { docs: !no_docs };
            let generated = cb3a_codegen::generate(&model, &opts)?;
            // The standard MIM's own clashes (HLAadjust under two parents...) are the same
            // for every FOM; show only what the user's modules caused.
            let own = generated.warnings.iter().filter(|w| !w.contains(".HLAmanager."));
            for warning in own.chain(&generated.notes) {
                eprintln!("note: {warning}");
            }
            match output {
                Some(path) => std::fs::write(&path, generated.source)
                    .map_err(|e| CliError::Other(format!("{}: cannot write: {e}", path.display())))?,
                None => write_stdout(&generated.source)?,
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// What a user wants to see after a check: counts, then each class with its attributes.
fn summary(model: &cb3a_fom::ObjectModel) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let attrs: usize = model.object_classes.iter().map(|c| c.attributes.len()).sum();
    let params: usize = model.interaction_classes.iter().map(|c| c.parameters.len()).sum();
    let _ = writeln!(
        out,
        "OK: {} object classes ({} attributes), {} interaction classes ({} parameters), {} datatypes",
        model.object_classes.len(),
        attrs,
        model.interaction_classes.len(),
        params,
        model.datatypes.len()
    );
    for (i, class) in model.object_classes.iter().enumerate() {
        if class.attributes.is_empty() || class.qualified_name.starts_with("HLAobjectRoot.HLAmanager") {
            continue;
        }
        let _ = writeln!(out, "  object {}", class.qualified_name);
        for a in model.all_attributes(i) {
            let _ = writeln!(out, "    {}: {}", a.name, datatype_or_none(&a.datatype));
        }
    }
    for (i, class) in model.interaction_classes.iter().enumerate() {
        if class.qualified_name.starts_with("HLAinteractionRoot.HLAmanager") {
            continue; // the MIM's management interactions would drown the user's own
        }
        let _ = writeln!(out, "  interaction {}", class.qualified_name);
        for p in model.all_parameters(i) {
            let _ = writeln!(out, "    {}: {}", p.name, datatype_or_none(&p.datatype));
        }
    }
    out
}

/// HLA 1.3 members and 1516 members declared with `NA` carry no datatype: say so rather
/// than print an empty type.
fn datatype_or_none(datatype: &str) -> &str {
    if datatype.is_empty() || datatype == "NA" { "no datatype" } else { datatype }
}

/// Prints to standard output; a reader that went away (`cb3a fom check X | head -1`) ends
/// the output quietly instead of failing the command.
fn write_stdout(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::Other(format!("cannot write to standard output: {e}")))
        }
        _ => Ok(()),
    }
}
