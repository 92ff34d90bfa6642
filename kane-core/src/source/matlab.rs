//! MATLAB/Octave: a function file `PREFIX.m` whose function returns a struct with the names,
//! the defaults (a column vector in parameter order) and a handle per output.

use std::fmt::Write;

use super::{Language, Model, Syntax, body, comment, literal};

struct Matlab;

impl Syntax for Matlab {
    fn input(&self, k: usize, _name: &str) -> String {
        format!("p({})", k + 1)
    }
}

/// A single-quoted MATLAB character vector.
fn chars(s: &str) -> String {
    format!("'{}'", s.replace('\'', "''"))
}

fn cell(items: Vec<&str>) -> String {
    let items: Vec<String> = items.into_iter().map(chars).collect();
    format!("{{{}}}", items.join(", "))
}

pub(crate) fn file(m: &Model<'_>) -> String {
    let d = m.d;
    let pre = &m.prefix;
    let mut o = String::new();
    let _ = writeln!(o, "function model = {pre}()");
    let mut heading = m.heading(Language::Matlab, 1);
    heading.insert(
        0,
        format!(
            "{}  the vehicle model as a struct.",
            pre.to_ascii_uppercase()
        ),
    );
    heading.insert(1, String::new());
    heading.extend([
        String::new(),
        format!("  model = {pre}(); M = model.mass(model.defaults);"),
        "p is a vector in parameter order (model.parameters); model.defaults holds the".into(),
        "declared values. Save this file as".to_string() + &format!(" {pre}.m."),
    ]);
    comment(&mut o, "% ", &heading);
    let _ = writeln!(o, "model.name = {};", chars(&d.name));
    let _ = writeln!(
        o,
        "model.dofs = {};",
        cell(d.dofs.iter().map(String::as_str).collect())
    );
    let _ = writeln!(
        o,
        "model.axles = {};",
        cell(d.tyres.iter().map(|t| t.axle.as_str()).collect())
    );
    let _ = writeln!(
        o,
        "model.parameters = {};",
        cell(m.parameter_names().collect())
    );
    o.push_str("model.defaults = [\n");
    for p in &d.parameters {
        let _ = writeln!(
            o,
            "    {}  % {} [{}]",
            literal(p.default),
            p.name,
            p.si_unit
        );
    }
    o.push_str("];\n");
    for f in &m.functions {
        let _ = writeln!(o, "model.{0} = @{0};", f.name);
    }
    o.push_str("end\n");
    for f in &m.functions {
        let b = body(m, f, &Matlab);
        let _ = writeln!(o, "\nfunction out = {}(p)\n% The {}.", f.name, f.doc);
        for (v, rhs) in &b.statements {
            let _ = writeln!(o, "{v} = {rhs};");
        }
        let _ = writeln!(o, "out = zeros({}, {});", f.rows, f.cols);
        for (i, e) in b.entries.iter().enumerate() {
            if e != &literal(0.0) {
                let _ = writeln!(o, "out({}, {}) = {e};", i / f.cols + 1, i % f.cols + 1);
            }
        }
        o.push_str("end\n");
    }
    o
}
