//! `.npy` and `.m` exports read back equal to the matrices they came from.

use kane_core::export;
use kane_core::numeric::LinearVehicle;
use nalgebra::DMatrix;

fn vehicles() -> Vec<LinearVehicle> {
    [
        include_str!("../../../vehicles/ron/b-double.ron"),
        include_str!("../../../vehicles/ron/sa5.ron"),
        include_str!("../../../vehicles/ron/quarter-car.ron"),
    ]
    .iter()
    .map(|src| {
        let v = kane_core::Vehicle::from_ron(src).expect("valid RON");
        kane_core::derive(&v)
            .expect("derives")
            .linear_vehicle()
            .expect("linear")
    })
    .collect()
}

fn read_npy(files: &[(String, Vec<u8>)], name: &str) -> DMatrix<f64> {
    let bytes = &files.iter().find(|(n, _)| n == name).expect(name).1;
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    let shape = npy.shape().to_vec();
    assert_eq!(shape.len(), 2, "{name}");
    assert_eq!(npy.order(), npyz::Order::C);
    let data: Vec<f64> = npy.into_vec().unwrap();
    DMatrix::from_row_slice(shape[0] as usize, shape[1] as usize, &data)
}

#[test]
fn npy_reads_back_bit_exact() {
    for lv in vehicles() {
        let files = export::npy_files(&lv).unwrap();
        assert_eq!(files.len(), 9);
        for (name, m) in export::named_matrices(&lv) {
            let back = read_npy(&files, &format!("{name}.npy"));
            assert_eq!(back, m, "{} {name}", lv.name);
        }
        assert_eq!(read_npy(&files, "M.npy"), lv.mass);
        assert_eq!(read_npy(&files, "K.npy"), lv.stiffness);
        let dofs = std::str::from_utf8(&files.iter().find(|(n, _)| n == "dofs.txt").unwrap().1)
            .unwrap()
            .to_string();
        assert_eq!(dofs.lines().collect::<Vec<_>>(), lv.dofs);
        let g = read_npy(&files, "G.npy");
        assert_eq!(g.nrows(), lv.tyres.len());
        for (i, c) in lv.tyres.iter().enumerate() {
            assert_eq!(g.row(i).iter().copied().collect::<Vec<_>>(), c.coupling);
        }
    }
}

/// A tiny reader for the subset of MATLAB the script uses: `name = [ rows; ];` matrices,
/// `name = zeros(r, c);`, and string/cell lines (returned verbatim).
type Parsed = (Vec<(String, DMatrix<f64>)>, Vec<(String, String)>);

fn parse_m(text: &str) -> Parsed {
    let mut mats = Vec::new();
    let mut other = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('%') {
            continue;
        }
        let (lhs, rhs) = line.split_once(" = ").expect("assignment");
        if rhs == "[" {
            let mut rows: Vec<Vec<f64>> = Vec::new();
            for l in lines.by_ref() {
                let l = l.trim();
                if l == "];" {
                    break;
                }
                let l = l.strip_suffix(';').expect("row ends with ;");
                rows.push(l.split_whitespace().map(|t| t.parse().unwrap()).collect());
            }
            let (r, c) = (rows.len(), rows[0].len());
            assert!(rows.iter().all(|x| x.len() == c));
            mats.push((
                lhs.to_string(),
                DMatrix::from_row_iterator(r, c, rows.into_iter().flatten()),
            ));
        } else if let Some(z) = rhs.strip_prefix("zeros(") {
            let z = z.strip_suffix(");").unwrap();
            let (r, c) = z.split_once(", ").unwrap();
            mats.push((
                lhs.to_string(),
                DMatrix::zeros(r.parse().unwrap(), c.parse().unwrap()),
            ));
        } else {
            other.push((lhs.to_string(), rhs.to_string()));
        }
    }
    (mats, other)
}

#[test]
fn matlab_script_parses_back_exact() {
    for lv in vehicles() {
        let text = export::matlab_script(&lv);
        let (mats, other) = parse_m(&text);
        let want = export::named_matrices(&lv);
        assert_eq!(mats.len(), want.len());
        for ((n1, m1), (n2, m2)) in mats.iter().zip(&want) {
            assert_eq!(n1, n2);
            assert_eq!(m1, m2, "{} {n1}", lv.name);
        }
        let dofs = &other.iter().find(|(n, _)| n == "dofs").unwrap().1;
        for d in &lv.dofs {
            assert!(dofs.contains(&format!("'{d}'")), "{dofs}");
        }
        assert!(
            other
                .iter()
                .any(|(n, v)| n == "name" && v == &format!("'{}';", lv.name))
        );
    }
}
