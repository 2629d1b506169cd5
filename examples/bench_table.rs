//! Regenerates the README's benchmark table from criterion's saved estimates, one column per
//! saved baseline, so the table is what the suite measured and not copied by hand.
//!
//! Save each build's run under a name (`cargo bench -- --save-baseline NAME`; an older commit's
//! worktree writes into this one's results with `CRITERION_HOME`), then run
//! `cargo run --release --example bench_table -- [--criterion DIR] [--group G]... [--ratio OLD/NEW]...
//! [--write FILE] NAME...`. Each `--ratio` adds a column of OLD's median over NEW's; without one,
//! two or more names get the first's over the last's. The README ("Measurements") has the
//! commands that compare two commits.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod common;

/// Where the table goes in `--write`'s file: everything between these lines is replaced.
const BEGIN: &str = "<!-- bench-table: begin -->";
const END: &str = "<!-- bench-table: end -->";

/// Median time in nanoseconds, by benchmark id and then by baseline name.
type Medians = BTreeMap<String, BTreeMap<String, f64>>;

/// What the command line asked for.
#[derive(Debug)]
struct Args {
    criterion: PathBuf,
    groups: Vec<String>,
    /// Baselines whose medians' ratio (the first's over the second's) gets a column.
    ratios: Vec<(String, String)>,
    write: Option<PathBuf>,
    baselines: Vec<String>,
}

fn main() -> std::process::ExitCode {
    common::exit_code(run)
}

fn run() -> Result<(), String> {
    let args = parse_args(std::env::args().skip(1))?;
    let medians = collect(&args.criterion, &args.baselines)?;
    let table = table(&medians, &args)?;
    match &args.write {
        None => print!("{table}"),
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let spliced = splice(&text, &table).map_err(|e| format!("{}: {e}", path.display()))?;
            std::fs::write(path, spliced).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    Ok(())
}

fn parse_args(mut it: impl Iterator<Item = String>) -> Result<Args, String> {
    let usage = "usage: bench_table [--criterion DIR] [--group G]... [--ratio OLD/NEW]... [--write FILE] BASELINE...";
    let mut args = Args {
        criterion: "target/criterion".into(),
        groups: Vec::new(),
        ratios: Vec::new(),
        write: None,
        baselines: Vec::new(),
    };
    while let Some(arg) = it.next() {
        let mut value = |flag: &str| it.next().ok_or(format!("{flag} needs a value; {usage}"));
        match arg.as_str() {
            "--criterion" => args.criterion = value("--criterion")?.into(),
            "--group" => args.groups.push(value("--group")?),
            "--ratio" => {
                let pair = value("--ratio")?;
                let (old, new) = pair.split_once('/').ok_or(format!("--ratio takes OLD/NEW, not `{pair}`"))?;
                args.ratios.push((old.to_owned(), new.to_owned()));
            }
            "--write" => args.write = Some(value("--write")?.into()),
            flag if flag.starts_with('-') => return Err(format!("unknown option `{flag}`; {usage}")),
            _ => args.baselines.push(arg),
        }
    }
    if args.baselines.is_empty() {
        return Err(format!("name at least one saved baseline (`cargo bench -- --save-baseline NAME`); {usage}"));
    }
    let named = |b: &String| args.baselines.contains(b);
    if let Some((old, new)) = args.ratios.iter().find(|(old, new)| !named(old) || !named(new)) {
        return Err(format!("--ratio {old}/{new}: name both as baselines too"));
    }
    if let [first, .., last] = args.baselines.as_slice()
        && args.ratios.is_empty()
    {
        args.ratios.push((first.clone(), last.clone()));
    }
    Ok(args)
}

/// Every benchmark under `root` that has one of the baselines saved, with its median.
fn collect(root: &Path, baselines: &[String]) -> Result<Medians, String> {
    if !root.is_dir() {
        return Err(format!("{} is not a folder of criterion results (run `cargo bench` first)", root.display()));
    }
    let mut medians = Medians::new();
    let mut folders = vec![root.to_path_buf()];
    while let Some(folder) = folders.pop() {
        let entries = std::fs::read_dir(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
        for entry in entries.flatten() {
            let path = entry.path();
            if !path.is_dir() {
                continue;
            }
            let name = entry.file_name().to_string_lossy().into_owned();
            if baselines.contains(&name) && path.join("benchmark.json").is_file() {
                let (id, median) = read_baseline(&path)?;
                medians.entry(id).or_default().insert(name, median);
            } else {
                folders.push(path);
            }
        }
    }
    Ok(medians)
}

/// A saved baseline's benchmark id and median (nanoseconds).
fn read_baseline(dir: &Path) -> Result<(String, f64), String> {
    let read = |file: &str| -> Result<serde_json::Value, String> {
        let path = dir.join(file);
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    };
    let id = read("benchmark.json")?["full_id"].as_str().map(str::to_owned);
    let median = read("estimates.json")?["median"]["point_estimate"].as_f64();
    match (id, median) {
        (Some(id), Some(median)) => Ok((id, median)),
        _ => Err(format!("{}: no `full_id` or no median estimate (not criterion 0.5's format?)", dir.display())),
    }
}

/// The Markdown table: one row per benchmark (by the groups' order, then by id), one column per
/// baseline, then one per ratio.
fn table(medians: &Medians, args: &Args) -> Result<String, String> {
    let (baselines, groups) = (&args.baselines, &args.groups);
    let rank = |id: &str| {
        let group = id.split('/').next().unwrap_or(id);
        groups.iter().position(|g| g == group)
    };
    let mut ids: Vec<&String> = medians.keys().filter(|id| groups.is_empty() || rank(id).is_some()).collect();
    if ids.is_empty() {
        return Err(format!("no benchmark has a saved baseline named {}", baselines.join(" or ")));
    }
    ids.sort_by_key(|id| (rank(id), *id));
    let mut out = format!("| benchmark | {} |", baselines.join(" | "));
    for (old, new) in &args.ratios {
        out += &format!(" {old} / {new} |");
    }
    out += &format!("\n|---|{}", "---:|".repeat(baselines.len() + args.ratios.len()));
    for id in ids {
        let row = &medians[id];
        out += &format!("\n| `{id}` |");
        for b in baselines {
            out += &format!(" {} |", row.get(b).map_or("—".into(), |&ns| duration(ns)));
        }
        for (old, new) in &args.ratios {
            let r = row.get(old).zip(row.get(new)).map_or("—".into(), |(a, b)| format!("{:.2}×", a / b));
            out += &format!(" {r} |");
        }
    }
    Ok(out + "\n")
}

/// A duration in nanoseconds with three significant digits and the unit that fits.
fn duration(ns: f64) -> String {
    let (value, unit) = match ns {
        n if n < 1e3 => (n, "ns"),
        n if n < 1e6 => (n / 1e3, "µs"),
        n if n < 1e9 => (n / 1e6, "ms"),
        n => (n / 1e9, "s"),
    };
    let decimals = if value >= 100.0 {
        0
    } else if value >= 10.0 {
        1
    } else {
        2
    };
    format!("{value:.decimals$} {unit}")
}

/// The text with the lines between the markers replaced by the table.
fn splice(text: &str, table: &str) -> Result<String, String> {
    let missing = || format!("no `{BEGIN}` line followed by an `{END}` line to put the table between");
    let begin = text.find(BEGIN).ok_or_else(missing)?;
    let after_begin = begin + text[begin..].find('\n').ok_or_else(missing)? + 1;
    let end = after_begin + text[after_begin..].find(END).ok_or_else(missing)?;
    Ok(format!("{}{table}{}", &text[..after_begin], &text[end..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn save(root: &Path, dir: &str, id: &str, baseline: &str, median: f64) {
        let dir = root.join(dir).join(baseline);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("benchmark.json"), format!(r#"{{"full_id":"{id}","group_id":"{id}"}}"#)).unwrap();
        let estimates = format!(r#"{{"mean":{{"point_estimate":1.0}},"median":{{"point_estimate":{median}}}}}"#);
        std::fs::write(dir.join("estimates.json"), estimates).unwrap();
    }

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    fn args(list: &[&str]) -> Args {
        parse_args(names(list).into_iter()).unwrap()
    }

    /// A criterion folder with two rounds of two builds; removed when dropped.
    struct Results(PathBuf);

    impl Results {
        fn new(name: &str) -> Results {
            let root = std::env::temp_dir().join(format!("bench-table-{name}-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&root);
            save(&root, "explain_toy", "explain/toy", "old", 3000.0);
            save(&root, "explain_toy", "explain/toy", "new", 2000.0);
            save(&root, "explain_toy", "explain/toy", "old2", 2500.0);
            save(&root, "explain_toy", "explain/toy", "new2", 2500.0);
            save(&root, "compile_monroe", "compile/monroe", "new", 1.74e6);
            save(&root, "eval/monroe-500", "eval/monroe-500", "old", 4.9e8);
            save(&root, "eval/monroe-500", "eval/monroe-500", "new", 1.2e9);
            save(&root, "ipc_x", "ipc/x", "new", 5.0);
            save(&root, "compile_toy", "compile/toy", "base", 1.0);
            Results(root)
        }
    }

    impl Drop for Results {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn one_row_per_benchmark_in_group_order_with_the_first_baseline_over_the_last() {
        let results = Results::new("default");
        let args = args(&["--group", "compile", "--group", "explain", "--group", "eval", "old", "new"]);
        let got = table(&collect(&results.0, &args.baselines).unwrap(), &args).unwrap();
        assert_eq!(
            got,
            "| benchmark | old | new | old / new |\n|---|---:|---:|---:|\n\
             | `compile/monroe` | — | 1.74 ms | — |\n\
             | `explain/toy` | 3.00 µs | 2.00 µs | 1.50× |\n\
             | `eval/monroe-500` | 490 ms | 1.20 s | 0.41× |\n"
        );
    }

    #[test]
    fn each_ratio_asked_for_gets_a_column() {
        let results = Results::new("ratios");
        let args =
            args(&["--group", "explain", "--ratio", "old/new", "--ratio", "old2/new2", "old", "new", "old2", "new2"]);
        let got = table(&collect(&results.0, &args.baselines).unwrap(), &args).unwrap();
        assert_eq!(
            got,
            "| benchmark | old | new | old2 | new2 | old / new | old2 / new2 |\n|---|---:|---:|---:|---:|---:|---:|\n\
             | `explain/toy` | 3.00 µs | 2.00 µs | 2.50 µs | 2.50 µs | 1.50× | 1.00× |\n"
        );
        let unnamed = parse_args(names(&["--ratio", "old/other", "old", "new"]).into_iter());
        assert!(unnamed.unwrap_err().contains("old/other"));
        assert!(parse_args(names(&["--ratio", "old", "old"]).into_iter()).is_err());
    }

    #[test]
    fn the_table_replaces_only_what_lies_between_the_markers() {
        let text = format!("intro\n{BEGIN}\n| old |\n{END}\nafter\n");
        assert_eq!(splice(&text, "| new |\n").unwrap(), format!("intro\n{BEGIN}\n| new |\n{END}\nafter\n"));
        assert!(splice("no markers\n", "| new |\n").unwrap_err().contains(BEGIN));
        assert!(splice(&format!("{END}\n{BEGIN}\n"), "| new |\n").is_err());
    }

    #[test]
    fn no_matching_baseline_is_an_error_that_names_it() {
        assert!(table(&Medians::new(), &args(&["now"])).unwrap_err().contains("now"));
        assert!(parse_args(std::iter::empty()).is_err());
        assert!(parse_args(names(&["--nope"]).into_iter()).unwrap_err().contains("--nope"));
    }

    #[test]
    fn durations_keep_three_significant_digits() {
        assert_eq!(duration(512.0), "512 ns");
        assert_eq!(duration(2345.0), "2.35 µs");
        assert_eq!(duration(38_400.0), "38.4 µs");
        assert_eq!(duration(2.5e9), "2.50 s");
    }
}
