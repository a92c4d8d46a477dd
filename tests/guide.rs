//! `docs/guide.md` links each equation of the paper to the line of the function that
//! computes it (`[`name`](../src/path.rs#L42)`). This test checks that every such link
//! still points at the definition of `name`, so that the guide cannot drift from the
//! code. When code moves, `GUIDE_FIX=1 cargo test --release --test guide` rewrites the
//! line numbers (and the test then passes); a link to a name that no longer exists fails
//! either way.

use std::path::Path;

/// A definition of `name` on `line`: `fn name`, `struct name`, `const name`, ...
fn defines(line: &str, name: &str) -> bool {
    ["fn", "struct", "const", "enum", "static", "mod"]
        .iter()
        .any(|kw| {
            line.split_whitespace()
                .collect::<Vec<_>>()
                .windows(2)
                .any(|w| {
                    w[0] == *kw
                        && w[1].strip_prefix(name).is_some_and(|rest| {
                            rest.is_empty() || rest.starts_with(['<', '(', ':', ' '])
                        })
                })
        })
}

#[test]
fn guide_links_point_at_the_functions_they_name() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let guide_path = root.join("docs/guide.md");
    let guide = std::fs::read_to_string(&guide_path).expect("docs/guide.md");
    let fix = std::env::var_os("GUIDE_FIX").is_some();
    let mut out = String::new();
    let mut rest = guide.as_str();
    let mut checked = 0;
    let mut wrong = Vec::new();
    // Links of the form [`name`](../src/file.rs#L12).
    while let Some(start) = rest.find("[`") {
        out.push_str(&rest[..start]);
        let link = &rest[start..];
        let Some(end) = link.find(')') else { break };
        let text = &link[..=end];
        let parsed = text
            .strip_prefix("[`")
            .and_then(|t| t.split_once("`]("))
            .and_then(|(name, target)| {
                let target = target.strip_suffix(')')?;
                let (file, line) = target.split_once("#L")?;
                Some((name, file.strip_prefix("../")?, line.parse::<usize>().ok()?))
            });
        let Some((name, file, line)) = parsed else {
            out.push_str(&link[..2]);
            rest = &link[2..];
            continue;
        };
        let source = std::fs::read_to_string(root.join(file))
            .unwrap_or_else(|e| panic!("docs/guide.md links to {file}: {e}"));
        let lines: Vec<&str> = source.lines().collect();
        let found = lines.iter().position(|l| defines(l, name)).map(|k| k + 1);
        checked += 1;
        match found {
            Some(k) if k == line => out.push_str(text),
            Some(k) => {
                wrong.push(format!("{name} in {file}: line {line}, defined at {k}"));
                out.push_str(&format!("[`{name}`](../{file}#L{k})"));
            }
            None => panic!("docs/guide.md links to `{name}`, which {file} does not define"),
        }
        rest = &link[end + 1..];
    }
    out.push_str(rest);
    assert!(checked > 20, "only {checked} links found in docs/guide.md");
    if fix && !wrong.is_empty() {
        std::fs::write(&guide_path, out).expect("rewrite docs/guide.md");
        eprintln!("rewrote {} line numbers in docs/guide.md", wrong.len());
        return;
    }
    assert!(
        wrong.is_empty(),
        "docs/guide.md points at moved lines (GUIDE_FIX=1 rewrites them):\n{}",
        wrong.join("\n")
    );
}

/// The body of `pub fn name` in `source` (from its signature to the closing brace at the
/// start of a line).
fn body_of<'a>(source: &'a str, name: &str) -> &'a str {
    let start = source
        .find(&format!("pub fn {name}<"))
        .or_else(|| source.find(&format!("pub fn {name}(")))
        .unwrap_or_else(|| panic!("no pub fn {name}"));
    let end = source[start..].find("\n}\n").expect("the function's end") + start;
    &source[start..end]
}

/// The calls that Fig. 1 of docs/guide.md lists directly under `parent` (the entries one
/// level deeper, each `module::function`, alternatives joined by " / " or "or").
fn children(tree: &str, parent: &str) -> Vec<Vec<String>> {
    let lines: Vec<&str> = tree.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.contains(&format!("── {parent}")))
        .unwrap_or_else(|| panic!("Fig. 1 lists no {parent}"));
    let depth = |l: &str| l.find("──").map(|k| l[..k].chars().count());
    let own = depth(lines[at]).expect("an entry");
    let mut out: Vec<Vec<String>> = Vec::new();
    for l in &lines[at + 1..] {
        let names = |text: &str| -> Vec<String> {
            text.split_whitespace()
                .filter(|w| w.contains("::"))
                .map(|w| w.rsplit("::").next().unwrap_or(w).to_string())
                .collect()
        };
        match depth(l) {
            Some(d) if d <= own => break,
            Some(d) if d == own + 4 => {
                let text = &l[l.find("──").unwrap() + "──".len()..];
                out.push(names(text.split("  ").next().unwrap_or(text)));
            }
            // "or continuity_density::..." continues the entry above it.
            None if l.trim_start_matches([' ', '│']).starts_with("or ") => {
                let text = l.trim_start_matches([' ', '│']);
                if let Some(last) = out.last_mut() {
                    last.extend(names(text.split("  ").next().unwrap_or(text)));
                }
            }
            _ => {}
        }
    }
    out
}

/// Fig. 1 of docs/guide.md against the code: the calls listed under `single_step` and
/// `time_step` are the calls of those functions, in their order, and every routine of
/// the port that `single_step` calls is listed.
#[test]
fn figure_1_lists_the_calls_of_single_step_and_time_step_in_order() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let guide = std::fs::read_to_string(root.join("docs/guide.md")).expect("docs/guide.md");
    let a = guide.find("## Figure 1").expect("docs/guide.md has Fig. 1");
    let tree = &guide[a..];
    let tree = &tree[tree.find("```text").expect("the tree")..];
    let tree = &tree[..tree[3..].find("```").expect("its end") + 3];
    for (file, function, parent) in [
        (
            "src/single_step.rs",
            "single_step",
            "single_step::single_step",
        ),
        (
            "src/time_integration.rs",
            "time_step",
            "time_integration::time_step",
        ),
    ] {
        let source = std::fs::read_to_string(root.join(file)).expect(file);
        let body = body_of(&source, function);
        let listed = children(tree, parent);
        assert!(listed.len() >= 3, "{parent}: {listed:?}");
        let mut from = 0;
        for names in &listed {
            // The first of the alternatives that the body calls after the previous entry.
            let at = names
                .iter()
                .filter_map(|n| body[from..].find(&format!("{n}(")).map(|k| from + k))
                .min();
            let Some(at) = at else {
                if names.iter().any(|n| n == "output" || n == "save_output") {
                    continue; // (the application's, after each step)
                }
                panic!("Fig. 1 lists {names:?} under {parent}; {file} does not call it there");
            };
            from = at + 1;
        }
        // Every function of the port imported into the file and called in the body is listed.
        let all: Vec<&String> = listed.iter().flatten().collect();
        for line in source.lines().filter(|l| l.starts_with("use crate::")) {
            let names = line
                .trim_end_matches(';')
                .rsplit("::")
                .next()
                .unwrap_or("")
                .trim_matches(['{', '}']);
            for n in names.split(',').map(str::trim) {
                let called = body.contains(&format!("{n}("))
                    && n.chars().all(|c| c.is_lowercase() || c == '_');
                assert!(
                    !called || all.iter().any(|m| *m == n),
                    "{file}: {function} calls {n}, which Fig. 1 does not list under {parent}"
                );
            }
        }
    }
}

/// The port's `single_step` and `time_integration` are SPHM's and Liu & Liu's alone: no
/// word of a method they lack.
#[test]
fn the_port_s_step_mentions_no_method_the_originals_lack() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let words = [
        "wall",
        "bod",
        "ghost",
        "dummy",
        "shift",
        "kernel_correction",
        "kernel correction",
        "tait",
        "morris",
        "density_diffusion",
        "density diffusion",
    ];
    for file in ["src/single_step.rs", "src/time_integration.rs"] {
        let text = std::fs::read_to_string(root.join(file))
            .expect(file)
            .to_lowercase();
        for w in words {
            assert!(!text.contains(w), "{file} mentions {w:?}");
        }
    }
}

/// `examples::shock_tube_parameters` (what the examples run, the port alone) is the
/// `sphm` profile of the shock tube.
#[test]
fn shock_tube_parameters_are_the_sphm_profile() {
    use sphm::app::config::Profile;
    use sphm::app::profiles::preset;
    use sphm::parameters::Example;
    let profile = preset(Example::ShockTube, Profile::Sphm).unwrap();
    assert!(profile.ext.is_unused());
    assert_eq!(
        sphm::examples::shock_tube_parameters::shock_tube_parameters(),
        profile.parameters()
    );
}
