//! `rotordyn check` and `rotordyn modes`.

use crate::cli::Cli;
use crate::context::setup;
use crate::output::{csv_string, num, Format};
use crate::summary::{check_table, modes_table, summary_json};
use anyhow::Result;
use rotordyn::analysis::modes::{modes_study, ModesOptions};

pub fn run_check(cli: &Cli) -> Result<()> {
    let ctx = setup(cli)?;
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

pub fn run_modes(cli: &Cli) -> Result<()> {
    let ctx = setup(cli)?;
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
        Format::Csv => print!("{}", crate::summary::modes_csv(&modes)?),
    }
    Ok(())
}
