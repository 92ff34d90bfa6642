//! Export a [`LinearVehicle`] for other tools: NumPy `.npy` files and a MATLAB/Octave script.
//!
//! JSON (`LinearVehicle::to_json_value`, `docs/json.md`) is the exchange form for programs;
//! these two are for people who load matrices into an interactive session:
//!
//! * **NumPy `.npy`** ([`npy_files`]): one little-endian `float64` C-order file per matrix,
//!   `numpy.load("M.npy")` in Python/SciPy, `npyz`/`ndarray-npy` in Rust, `npy-matlab` in
//!   MATLAB. Bit-exact.
//! * **MATLAB/Octave `.m`** ([`matlab_script`]): a script that defines the matrices as
//!   variables (`run vehicle.m` or `source vehicle.m`). Numbers are printed in the shortest
//!   form that reads back to the same `f64`, so it is exact too.
//!
//! Both carry the same set, named as in the equation of motion
//! `M q'' + C q' + K q = K_w w + C_w w'` (see [`crate::numeric`]):
//!
//! | name | shape | meaning |
//! |---|---|---|
//! | `M`, `C`, `K` | n x n | mass, damping, stiffness (tyres included) |
//! | `G` | t x n | tyre coupling: row `i` is `g_i`, tyre-top displacement `G q` |
//! | `Kw`, `Cw` | n x t | tyre-input matrices, column `i` is `k_i g_i`, `c_i g_i` |
//! | `tyres` | t x 5 | per tyre: `dof` (0-based, -1 if none), `offset_m`, `k_t` N/m, `c_t` N s/m, `W` N |
//!
//! plus the DOF and axle names (`dofs.txt`, `axles.txt` beside the `.npy` files; cell arrays
//! `dofs`, `axles` in the script).
//!
//! This module builds the files' contents and writes none itself: the caller owns the rules
//! for outputs (links, special files, atomic replacement), as the `vbi` command line does
//! through `vbi_solver::files`.

use std::fmt::Write as _;
use std::io;

use nalgebra::DMatrix;
use npyz::WriterBuilder;

use crate::numeric::LinearVehicle;

/// The tyre coupling matrix `G` (tyres x DOFs): row `i` is [`crate::numeric::Tyre::coupling`].
pub fn coupling_matrix(lv: &LinearVehicle) -> DMatrix<f64> {
    let n = lv.ndof();
    DMatrix::from_fn(lv.tyres.len(), n, |i, j| {
        lv.tyres[i].coupling.get(j).copied().unwrap_or(0.0)
    })
}

/// The tyre table (tyres x 5): `dof` (-1 when the tyre sits under a body point),
/// `offset_m`, `tyre_stiffness`, `tyre_damping`, `static_load_n`.
pub fn tyre_table(lv: &LinearVehicle) -> DMatrix<f64> {
    DMatrix::from_fn(lv.tyres.len(), 5, |i, j| {
        let c = &lv.tyres[i];
        match j {
            0 => c.dof.map_or(-1.0, |d| d as f64),
            1 => c.offset_m,
            2 => c.tyre_stiffness,
            3 => c.tyre_damping,
            _ => c.static_load_n,
        }
    })
}

/// Every exported matrix with its name, in file order.
pub fn named_matrices(lv: &LinearVehicle) -> Vec<(&'static str, DMatrix<f64>)> {
    let (kw, cw) = lv.input_matrices();
    vec![
        ("M", lv.mass.clone()),
        ("C", lv.damping.clone()),
        ("K", lv.stiffness.clone()),
        ("G", coupling_matrix(lv)),
        ("Kw", kw),
        ("Cw", cw),
        ("tyres", tyre_table(lv)),
    ]
}

/// Write one matrix as a 2-D little-endian `float64` C-order `.npy` stream.
pub fn write_npy_matrix(w: impl io::Write, m: &DMatrix<f64>) -> io::Result<()> {
    let mut writer = npyz::WriteOptions::<f64>::new()
        .default_dtype()
        .shape(&[m.nrows() as u64, m.ncols() as u64])
        .writer(w)
        .begin_nd()?;
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            writer.push(&m[(r, c)])?;
        }
    }
    writer.finish()
}

/// The files of the NumPy export, named and in order: `M.npy`, `C.npy`, `K.npy`, `G.npy`,
/// `Kw.npy`, `Cw.npy`, `tyres.npy`, `dofs.txt` and `axles.txt` (one name a line).
pub fn npy_files(lv: &LinearVehicle) -> io::Result<Vec<(String, Vec<u8>)>> {
    let mut files = Vec::new();
    for (name, m) in named_matrices(lv) {
        let mut bytes = Vec::new();
        write_npy_matrix(&mut bytes, &m)?;
        files.push((format!("{name}.npy"), bytes));
    }
    for (file, names) in [
        ("dofs.txt", lv.dofs.clone()),
        (
            "axles.txt",
            lv.tyres.iter().map(|c| c.axle.clone()).collect(),
        ),
    ] {
        let mut text = names.join("\n");
        text.push('\n');
        files.push((file.to_string(), text.into_bytes()));
    }
    Ok(files)
}

fn matlab_string(s: &str) -> String {
    format!("'{}'", s.replace('\'', "''"))
}

/// A MATLAB/Octave script defining `name`, `dofs`, `axles` (cell arrays of char) and the
/// matrices `M`, `C`, `K`, `G`, `Kw`, `Cw`, `tyres` (see the module docs). Numbers are
/// written in the shortest exponent form that parses back to the same `f64`.
pub fn matlab_script(lv: &LinearVehicle) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "% Linear vehicle model `{}` exported by kane-vbi (SI units, radians).",
        lv.name.replace('\n', " ")
    );
    let _ = writeln!(
        s,
        "% M q'' + C q' + K q = Kw w + Cw w'; tyre-top displacement G q."
    );
    let _ = writeln!(
        s,
        "% tyres columns: dof (0-based, -1 none), offset_m, k_t N/m, c_t N s/m, W N."
    );
    let _ = writeln!(s, "name = {};", matlab_string(&lv.name));
    for (var, names) in [
        ("dofs", lv.dofs.clone()),
        ("axles", lv.tyres.iter().map(|c| c.axle.clone()).collect()),
    ] {
        let cells: Vec<String> = names.iter().map(|n| matlab_string(n)).collect();
        let _ = writeln!(s, "{var} = {{{}}};", cells.join(", "));
    }
    for (name, m) in named_matrices(lv) {
        if m.nrows() == 0 || m.ncols() == 0 {
            let _ = writeln!(s, "{name} = zeros({}, {});", m.nrows(), m.ncols());
            continue;
        }
        let _ = writeln!(s, "{name} = [");
        for r in 0..m.nrows() {
            let row: Vec<String> = (0..m.ncols()).map(|c| format!("{:e}", m[(r, c)])).collect();
            let _ = writeln!(s, "  {};", row.join(" "));
        }
        let _ = writeln!(s, "];");
    }
    s
}
