//! The fuzzer's table, CSV and chart.

use super::{Args, Case, Class, DirState, Outcome};
use crate::common::{create_dir, write_file, write_table};
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use std::collections::BTreeMap;
use std::path::Path;

const IN_MEMORY: &str = "a CSV record writes to memory";

/// Writes the tables, the CSV and the chart; `wall` is the seconds of the
/// whole fuzz run (the `--parts 3` reruns and the earlier runs the
/// output-directory states copy included).
pub(super) fn report(
    args: &Args,
    out: &Path,
    cases: &[Case],
    wall: f64,
) -> Result<(), pfem::Error> {
    let mut by_outcome: BTreeMap<Outcome, usize> = BTreeMap::new();
    let mut by_exit: BTreeMap<String, usize> = BTreeMap::new();
    for c in cases {
        *by_outcome.entry(c.ended.outcome).or_default() += 1;
        let e = c
            .ended
            .exit
            .map_or("signal / killed".to_string(), |e| format!("exit {e}"));
        *by_exit.entry(e).or_default() += 1;
    }
    let slowest = cases
        .iter()
        .max_by(|a, b| a.ended.seconds.total_cmp(&b.ended.seconds));
    let peak = cases.iter().map(|c| c.ended.peak_kib).max().unwrap_or(0);
    let failed = cases.iter().filter(|c| c.ended.outcome.failed()).count();
    let mut header = vec!["outcome".to_string()];
    header.extend(Class::ALL.iter().map(|c| c.name().to_string()));
    header.push("all".into());
    let mut t = Markdown::new(&header);
    let count = |keep: &dyn Fn(&Case) -> bool| cases.iter().filter(|c| keep(c)).count();
    for o in by_outcome.keys() {
        let mut row = vec![o.name().to_string()];
        row.extend(
            Class::ALL
                .iter()
                .map(|k| count(&|c| c.class == *k && c.ended.outcome == *o).to_string()),
        );
        row.push(count(&|c| c.ended.outcome == *o).to_string());
        t.row(&row);
    }
    let mut row = vec!["cases".to_string()];
    row.extend(
        Class::ALL
            .iter()
            .map(|k| count(&|c| c.class == *k).to_string()),
    );
    row.push(cases.len().to_string());
    t.row(&row);
    let mut d = Markdown::new(&[
        "output directory",
        "--overwrite",
        "cases",
        "exit 0",
        "exit 2",
        "exit 1",
        "failed",
    ]);
    for state in DirState::ALL {
        for overwrite in [false, true] {
            let of = |c: &Case| c.state == state && c.overwrite == overwrite;
            let n = count(&of);
            if n == 0 {
                continue;
            }
            let exit = |e: i32| count(&|c| of(c) && c.ended.exit == Some(e)).to_string();
            d.row(&[
                state.name().to_string(),
                if overwrite { "yes" } else { "no" }.to_string(),
                n.to_string(),
                exit(0),
                exit(2),
                exit(1),
                count(&|c| of(c) && c.ended.outcome.failed()).to_string(),
            ]);
        }
    }
    let compared = count(&|c| c.parts_compared);
    let differ = count(&|c| c.ended.outcome == Outcome::PartsDiffer);
    let exits: Vec<String> = by_exit.iter().map(|(e, n)| format!("{e}: {n}")).collect();
    let mut text = format!(
        "{} cases (seed {}, memory budget {} GiB, address space {} GiB, ≤ {} steps each): \
         {failed} failed (panic, abort, hang, unlocated message, non-finite output, a \
         difference with --parts or a broken output-directory rule)\n\n{t}\n{d}\n\
         {}; layered cases that ran, run again at --parts 3 and compared: {compared}, \
         {differ} differ\n",
        cases.len(),
        args.seed,
        args.memory_gib,
        args.address_space_gib,
        args.steps,
        exits.join(", "),
    );
    if let Some(s) = slowest {
        text.push_str(&format!(
            "slowest case: {} ({}, {}, {}) {:.2} s, {}\n",
            s.index,
            s.class.name(),
            s.base,
            s.mutations.join("; "),
            s.ended.seconds,
            s.ended.outcome.name()
        ));
    }
    text.push_str(&format!(
        "peak memory of a case: {:.1} MiB; the cases' runs {:.0} s, {wall:.0} s in all\n",
        peak as f64 / 1024.0,
        cases.iter().map(|c| c.ended.seconds).sum::<f64>()
    ));
    println!("{text}");
    create_dir(out)?;
    let md = write_table(out, "fuzz", &text)?;
    let csv_path = out.join("fuzz.csv");
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "case",
        "class",
        "base",
        "output_dir",
        "overwrite",
        "parts_compared",
        "mutations",
        "exit",
        "outcome",
        "seconds",
        "peak_kib",
        "message",
    ])
    .expect(IN_MEMORY);
    for c in cases {
        w.write_record([
            c.index.to_string(),
            c.class.name().to_string(),
            c.base.clone(),
            c.state.name().to_string(),
            c.overwrite.to_string(),
            c.parts_compared.to_string(),
            c.mutations.join("; "),
            c.ended.exit.map_or("-".into(), |e| e.to_string()),
            c.ended.outcome.name().to_string(),
            format!("{:.4}", c.ended.seconds),
            c.ended.peak_kib.to_string(),
            c.ended.message.clone(),
        ])
        .expect(IN_MEMORY);
    }
    write_file(&csv_path, w.into_inner().expect(IN_MEMORY))?;
    // Each outcome's seconds sorted: the share of its cases (x) that took
    // at most y seconds.
    let curves: Vec<Curve> = by_outcome
        .keys()
        .map(|o| {
            let mut s: Vec<f64> = cases
                .iter()
                .filter(|c| c.ended.outcome == *o)
                .map(|c| c.ended.seconds.max(1e-4))
                .collect();
            s.sort_by(f64::total_cmp);
            let n = s.len() as f64;
            Curve {
                name: format!("{} ({})", o.name(), s.len()),
                points: s
                    .iter()
                    .enumerate()
                    .map(|(i, &t)| (100.0 * (i as f64 + 1.0) / n, t))
                    .collect(),
            }
        })
        .collect();
    let png = out.join("fuzz.png");
    line_chart(
        &png,
        "Scene fuzzer: seconds per case, sorted, by outcome",
        "share of the outcome's cases (%)",
        "seconds",
        &curves,
        false,
        true,
    )?;
    println!(
        "wrote {}, {} and {}",
        md.display(),
        csv_path.display(),
        png.display()
    );
    if failed > 0 {
        return Err(pfem::Error::Mesh {
            step: 0,
            message: format!(
                "{failed} fuzz case(s) failed; their scenes are in {}",
                out.join("fuzz/failures").display()
            ),
        });
    }
    Ok(())
}
