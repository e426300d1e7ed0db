//! `rotordyn check` and `rotordyn modes`.

use crate::cli::run::{App, Format, Global, Run};
use anyhow::Result;
use rotordyn::analysis::modes::{modes_study, ModesOptions};
use rotordyn_io::output::{csv_string, num};
use rotordyn_io::summary::{check_table, modes_table, summary_json};

/// Options of `rotordyn check`: the global ones only.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {}

impl Run for CheckArgs {
    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run_check(g)
    }
}

/// Options of `rotordyn modes`: the global ones only.
#[derive(Debug, clap::Args)]
pub struct ModesArgs {}

impl Run for ModesArgs {
    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run_modes(g)
    }
}

fn run_check(cli: &Global) -> Result<()> {
    let ctx = cli.setup()?;
    let s = &ctx.system;
    let modes = modes_study(s, &ModesOptions::default())?;
    match cli.format {
        Format::Table => {
            print!("{}", check_table(s, &ctx.loaded.source));
            println!();
            print!("{}", modes_table(s, &modes));
        }
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(&summary_json(
                s,
                &modes,
                &ctx.loaded.source,
                &ctx.loaded.table
            ))?
        ),
        Format::Csv => {
            // flat quantity,value rows of the scalar summary
            let v = summary_json(s, &modes, &ctx.loaded.source, &ctx.loaded.table);
            let mut rows = Vec::new();
            flatten("", &v, &mut rows);
            print!("{}", csv_string(&["quantity", "value"], &rows)?);
        }
    }
    Ok(())
}

fn flatten(prefix: &str, v: &serde_json::Value, rows: &mut Vec<Vec<String>>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, rows);
            }
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), x, rows);
            }
        }
        serde_json::Value::Number(n) => rows.push(vec![
            prefix.to_string(),
            n.as_f64().map(num).unwrap_or_else(|| n.to_string()),
        ]),
        other => rows.push(vec![
            prefix.to_string(),
            other
                .as_str()
                .map(str::to_string)
                .unwrap_or_else(|| other.to_string()),
        ]),
    }
}

fn run_modes(cli: &Global) -> Result<()> {
    let ctx = cli.setup()?;
    let s = &ctx.system;
    let modes = modes_study(s, &ModesOptions::default())?;
    match cli.format {
        Format::Table => print!("{}", modes_table(s, &modes)),
        Format::Json => println!(
            "{}",
            serde_json::to_string_pretty(&summary_json(
                s,
                &modes,
                &ctx.loaded.source,
                &ctx.loaded.table
            ))?
        ),
        Format::Csv => print!("{}", rotordyn_io::summary::modes_csv(&modes)?),
    }
    Ok(())
}
