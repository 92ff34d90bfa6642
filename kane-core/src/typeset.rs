//! Typeset documents from a [`Derivation`]: the symbolic matrices as LaTeX or Markdown.
//! (Formerly `codegen`, a name that promised Rust code; that is `kane-derive`'s `emit_tape`.)
//!
//! - [`equations_document`] (and [`vehicle_equations`] from a description) prints the symbolic `M`, `C`, `K` and the tyre-input matrices in
//!   the parameters, entry by entry, as the paper's Appendix A does (LaTeX or Markdown).
//! - [`param_field`] is the Rust field name of a parameter, shared by the `vehicle!` macro's
//!   generated `Params` struct and these documents.
//!
//! Rust *token* emission lives in `kane-derive` (it needs `proc-macro2`, which `kane-core`
//! does not depend on): the tape's straight-line form ([`crate::sym::Tape`]) is the shared
//! lowering, and each side prints it in its own medium.

use std::fmt::Write;

use crate::Derivation;
use crate::kane::SymMatrix;
use crate::model::StaticLoads;
use crate::sym::{LatexNames, Printer};

/// The Rust field name of a parameter: `tractor.mass` -> `tractor_mass`, `k_s_steer` stays.
pub fn param_field(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) || s.is_empty() {
        s.insert(0, '_');
    }
    s
}

/// Output format of [`equations_document`].
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Format {
    /// A LaTeX fragment (`\section*`, `tabular`, `align*`), to `\input` into a document.
    Latex,
    /// Markdown with `$$ ... $$` display math (GitHub, mdBook with KaTeX).
    Markdown,
}

/// A document format name that is neither `latex` nor `markdown`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown format `{0}` (expected latex or markdown)")]
pub struct UnknownFormat(pub String);

impl std::str::FromStr for Format {
    type Err = UnknownFormat;
    fn from_str(s: &str) -> Result<Format, UnknownFormat> {
        match s {
            "latex" | "tex" => Ok(Format::Latex),
            "markdown" | "md" => Ok(Format::Markdown),
            other => Err(UnknownFormat(other.to_string())),
        }
    }
}

fn tex_text(s: &str) -> String {
    s.replace('\\', "\\textbackslash{}")
        .replace('_', "\\_")
        .replace('&', "\\&")
        .replace('%', "\\%")
        .replace('#', "\\#")
}

/// A unit (`kg m^2`, `m/s^2`) in LaTeX text mode: a power is a superscript in math mode
/// (`kg m$^{2}$`), since `^` in text mode stops TeX.
fn tex_unit(s: &str) -> String {
    let mut out = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '^' {
            let mut power = String::new();
            while let Some(&d) = chars.peek() {
                if d.is_ascii_digit() || (d == '-' && power.is_empty()) {
                    power.push(d);
                    chars.next();
                } else {
                    break;
                }
            }
            out += &format!("$^{{{power}}}$");
        } else {
            out += &tex_text(&c.to_string());
        }
    }
    out
}

fn md_text(s: &str) -> String {
    s.replace('|', "\\|")
}

/// A named parameter's LaTeX in the dynamicist's style: `k_s_steer` -> `k_{s,\mathrm{steer}}`,
/// `m_drive` -> `m_{\mathrm{drive}}`, `c_t` -> `c_{t}`. Automatic names (`unit.field`) keep
/// the engine's spelling (`M_{\mathrm{tractor}}`).
fn latex_symbol(name: &str, latex: &str) -> String {
    let parts: Vec<&str> = name.split('_').collect();
    let simple = !name.contains('.')
        && parts
            .iter()
            .all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_alphanumeric()));
    if !simple || parts[0].chars().count() != 1 {
        return latex.to_string();
    }
    if parts.len() == 1 {
        return parts[0].to_string();
    }
    let sub: Vec<String> = parts[1..]
        .iter()
        .map(|p| {
            if p.chars().count() == 1 {
                p.to_string()
            } else {
                format!("\\mathrm{{{p}}}")
            }
        })
        .collect();
    format!("{}_{{{}}}", parts[0], sub.join(","))
}

fn num(v: f64) -> String {
    format!("{v}")
}

/// The symbolic equations of a vehicle as a document: DOFs, parameters (symbol, default,
/// unit), tyres, and every non-zero entry of `M`, `C`, `K` (upper triangle: they are
/// symmetric), `K_w`, `C_w` and the static generalized force `f_0`, in the parameters.
///
/// The output is deterministic (a test regenerates `docs/vehicles/*.md` and compares).
pub fn equations_document(d: &Derivation, format: Format) -> String {
    // Each parameter's symbol in the dynamicist's style, unless two would read alike (a named
    // `k_s_front` and the front axle's own suspension stiffness both give `k_{s,front}`): those
    // keep the engine's spellings, which differ. The parameter table prints the same symbols.
    let styled: Vec<String> = (d.parameters.iter())
        .map(|p| latex_symbol(&p.name, &p.latex))
        .collect();
    let symbols: Vec<String> = (d.parameters.iter().zip(&styled))
        .map(|(p, s)| match styled.iter().filter(|t| *t == s).count() {
            1 => s.clone(),
            _ => p.latex.clone(),
        })
        .collect();
    let names: LatexNames = (d.parameters.iter().zip(&symbols))
        .map(|(p, s)| (p.symbol, s.clone()))
        .collect();
    let pr = Printer::latex(&d.arena, &names);
    let md = format == Format::Markdown;
    let mut o = String::new();
    let n = d.dofs.len();
    let nc = d.tyres.len();
    let text = |s: &str| if md { md_text(s) } else { tex_text(s) };

    // Header.
    if md {
        let _ = writeln!(o, "# Equations of motion: `{}`\n", d.name);
        let _ = writeln!(
            o,
            "Generated by `kane_core::typeset::equations_document` from the description `{}`; do not edit by hand.\n",
            d.name
        );
        let _ = writeln!(
            o,
            "Linearized about the level static configuration: `M q'' + C q' + K q = K_w w + C_w w' + f_0`, \
             with `q` the independent coordinates (SI units, displacements positive upward, pitch positive nose-down), \
             `w` the elevation of the surface under each tyre and `f_0` the static generalized force (gravity). \
             {n} degrees of freedom, {nc} tyres. Static loads of the description: {}.\n",
            match d.static_loads {
                StaticLoads::Given => "given (axle loads)",
                StaticLoads::Equilibrium => "model equilibrium",
            }
        );
    } else {
        let _ = writeln!(
            o,
            "% Generated by kane_core::typeset::equations_document; do not edit."
        );
        let _ = writeln!(
            o,
            "\\section*{{Equations of motion: {}}}",
            tex_text(&d.name)
        );
        let _ = writeln!(
            o,
            "Linearized about the level static configuration: $M\\ddot q + C\\dot q + K q = K_w w + C_w \\dot w + f_0$; \
             {n} degrees of freedom, {nc} tyres.\n"
        );
    }

    // DOFs.
    if md {
        let _ = writeln!(o, "## Degrees of freedom\n\n| # | DOF |\n|---:|:---|");
        for (i, q) in d.dofs.iter().enumerate() {
            let _ = writeln!(o, "| {} | `{}` |", i + 1, q);
        }
        o.push('\n');
    } else {
        let _ = writeln!(
            o,
            "\\subsection*{{Degrees of freedom}}\n\\begin{{tabular}}{{rl}}"
        );
        for (i, q) in d.dofs.iter().enumerate() {
            let _ = writeln!(o, "{} & \\texttt{{{}}} \\\\", i + 1, tex_text(q));
        }
        let _ = writeln!(o, "\\end{{tabular}}\n");
    }

    // Parameters.
    if md {
        let _ = writeln!(
            o,
            "## Parameters\n\n| Name | Field | Symbol | Default | Unit |\n|:---|:---|:---|---:|:---|"
        );
        for (p, symbol) in d.parameters.iter().zip(&symbols) {
            let _ = writeln!(
                o,
                "| `{}` | `{}` | ${}$ | {} | {} |",
                p.name,
                param_field(&p.name),
                symbol,
                num(p.default),
                text(p.si_unit)
            );
        }
        o.push('\n');
    } else {
        let _ = writeln!(o, "\\subsection*{{Parameters}}\n\\begin{{tabular}}{{llrl}}");
        for (p, symbol) in d.parameters.iter().zip(&symbols) {
            let _ = writeln!(
                o,
                "\\texttt{{{}}} & ${}$ & {} & {} \\\\",
                tex_text(&p.name),
                symbol,
                num(p.default),
                tex_unit(p.si_unit)
            );
        }
        let _ = writeln!(o, "\\end{{tabular}}\n");
    }

    // Tyres.
    if md {
        let _ = writeln!(
            o,
            "## Tyres\n\n| # | Axle | DOF | Position $x$ (from the lead unit's CG) | $k_t$ | $c_t$ | Given load, kg |\n|---:|:---|:---|:---|:---|:---|:---|"
        );
    } else {
        let _ = writeln!(o, "\\subsection*{{Tyres}}\n\\begin{{tabular}}{{rlllll}}");
    }
    for (i, c) in d.tyres.iter().enumerate() {
        let dof = c
            .dof
            .map_or("(body point)".to_string(), |k| d.dofs[k].clone());
        let load = c
            .given_load_kg
            .map_or("-".to_string(), |l| format!("${}$", pr.print(l)));
        if md {
            let _ = writeln!(
                o,
                "| {} | `{}` | `{}` | ${}$ | ${}$ | ${}$ | {} |",
                i + 1,
                c.axle,
                dof,
                pr.print(c.x),
                pr.print(c.stiffness),
                pr.print(c.damping),
                load
            );
        } else {
            let _ = writeln!(
                o,
                "{} & \\texttt{{{}}} & ${}$ & ${}$ & ${}$ & {} \\\\",
                i + 1,
                tex_text(&c.axle),
                pr.print(c.x),
                pr.print(c.stiffness),
                pr.print(c.damping),
                load
            );
        }
    }
    if md {
        o.push('\n');
    } else {
        let _ = writeln!(o, "\\end{{tabular}}\n");
    }

    // Matrices.
    let lin = &d.linear;
    let mats: [(&str, &str, &str, &SymMatrix, bool); 5] = [
        ("Mass matrix", "M", "M", &lin.mass, true),
        ("Damping matrix", "C", "C", &lin.damping, true),
        ("Stiffness matrix", "K", "K", &lin.stiffness, true),
        (
            "Tyre-input stiffness",
            "K_w",
            "K^{w}",
            &lin.input_stiffness,
            false,
        ),
        (
            "Tyre-input damping",
            "C_w",
            "C^{w}",
            &lin.input_damping,
            false,
        ),
    ];
    for (title, sym, entry, m, symmetric) in mats {
        let mut entries = Vec::new();
        for r in 0..m.rows {
            for c in 0..m.cols {
                if symmetric && c < r {
                    continue;
                }
                let e = m.data[r * m.cols + c];
                if !d.arena.is_zero(e) {
                    entries.push(format!(
                        "{entry}_{{{},{}}} &= {}",
                        r + 1,
                        c + 1,
                        pr.print(e)
                    ));
                }
            }
        }
        let note = if symmetric {
            format!(
                " ({}x{}, symmetric: upper triangle; entries not listed are zero)",
                m.rows, m.cols
            )
        } else {
            format!(
                " ({}x{}, column j is tyre j; entries not listed are zero)",
                m.rows, m.cols
            )
        };
        if md {
            let _ = writeln!(o, "## {title} ${sym}${note}\n\n$$\n\\begin{{aligned}}");
        } else {
            let _ = writeln!(
                o,
                "\\subsection*{{{title} ${sym}$}}\n{}\n\\begin{{align*}}",
                tex_text(note.trim())
            );
        }
        let _ = writeln!(o, "{}", entries.join(" \\\\\n"));
        if md {
            let _ = writeln!(o, "\\end{{aligned}}\n$$\n");
        } else {
            let _ = writeln!(o, "\\end{{align*}}\n");
        }
    }
    let f0: Vec<String> = lin
        .static_force
        .iter()
        .enumerate()
        .filter(|(_, e)| !d.arena.is_zero(**e))
        .map(|(i, e)| format!("f_{{0,{}}} &= {}", i + 1, pr.print(*e)))
        .collect();
    if md {
        let _ = writeln!(
            o,
            "## Static generalized force $f_0$ (gravity)\n\n$$\n\\begin{{aligned}}"
        );
    } else {
        let _ = writeln!(
            o,
            "\\subsection*{{Static generalized force $f_0$}}\n\\begin{{align*}}"
        );
    }
    let _ = writeln!(o, "{}", f0.join(" \\\\\n"));
    if md {
        let _ = writeln!(o, "\\end{{aligned}}\n$$");
    } else {
        let _ = writeln!(o, "\\end{{align*}}");
    }
    o
}

/// Derive a description and print its equations: what `vbi vehicle equations NAME|FILE.ron
/// --format latex|markdown` prints.
pub fn vehicle_equations(
    vehicle: &crate::Vehicle,
    format: Format,
) -> Result<String, crate::ModelError> {
    Ok(equations_document(&crate::derive(vehicle)?, format))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_names_are_identifiers() {
        assert_eq!(param_field("tractor.mass"), "tractor_mass");
        assert_eq!(param_field("k_s_steer"), "k_s_steer");
        assert_eq!(param_field("1x"), "_1x");
    }

    #[test]
    fn latex_of_named_parameters() {
        assert_eq!(latex_symbol("k_s_steer", ""), "k_{s,\\mathrm{steer}}");
        assert_eq!(latex_symbol("c_t", ""), "c_{t}");
        assert_eq!(latex_symbol("m", ""), "m");
        assert_eq!(latex_symbol("tractor.mass", "M"), "M");
        assert_eq!(latex_symbol("mass_total", "X"), "X");
    }

    /// Two parameters never print alike: a named `k_s_front` and the front axle's own
    /// suspension stiffness would both read `k_{s,front}` (a defect found by trying it:
    /// `K_{1,1} = k_{s,front} + k_{s,front}` for 3e5 and 8e5 N/m), so both keep the engine's
    /// spellings; the parameter table prints the symbols the equations use; a unit's power is a
    /// superscript in math mode, which TeX's text mode needs.
    #[test]
    fn parameters_that_would_read_alike_keep_distinct_symbols() {
        let v = crate::Vehicle::from_ron(
            r#"Vehicle(name: "collide", gravity: 9.81, parameters: { "k_s_front": 8.0e5 },
             units: [Unit(name: "body", mass: 12000.0, pitch_inertia: Some(40000.0))],
             axles: [Axle(name: "front", unit: "body", x: 2.0, role: Steer, mass: Some(600.0),
                       suspension: Some(SpringDamper(stiffness: 3.0e5, damping: 1.0e4)),
                       tyre: SpringDamper(stiffness: 1.5e6)),
                     Axle(name: "rear", unit: "body", x: -3.0, role: Drive, mass: Some(900.0),
                       suspension: Some(SpringDamper(stiffness: "k_s_front", damping: 2.0e4)),
                       tyre: SpringDamper(stiffness: 3.0e6))],
             static_loads: Equilibrium)"#,
        )
        .unwrap();
        let d = crate::derive(&v).unwrap();
        let md = equations_document(&d, Format::Markdown);
        let k11 = md.lines().find(|l| l.starts_with("K_{1,1} &=")).unwrap();
        let terms: Vec<&str> = k11["K_{1,1} &=".len()..]
            .trim_end_matches(" \\\\")
            .split(" + ")
            .map(str::trim)
            .collect();
        assert_eq!(terms.len(), 2, "{k11}");
        assert_ne!(terms[0], terms[1], "{k11}");
        for t in &terms {
            assert!(
                md.contains(&format!("| ${t}$ |")),
                "{t} is not in the table:\n{md}"
            );
        }
        let tex = equations_document(&d, Format::Latex);
        assert!(tex.contains("m/s$^{2}$") && !tex.contains("m/s^2"), "{tex}");
    }

    #[test]
    fn an_unknown_format_is_a_typed_error() {
        assert_eq!("md".parse::<Format>(), Ok(Format::Markdown));
        let e = "pdf".parse::<Format>().unwrap_err();
        assert_eq!(e, UnknownFormat("pdf".into()));
        assert_eq!(
            e.to_string(),
            "unknown format `pdf` (expected latex or markdown)"
        );
    }
}
