//! The parameter file.

use tiresweep::params::{default_toml, Config};

#[test]
fn default_file_parses_back_to_the_reference_tire() {
    let c = Config::from_toml(&default_toml()).expect("default file parses");
    assert_eq!(c, Config::default());
    c.validate().unwrap();
}

#[test]
fn partial_file_keeps_the_other_defaults() {
    let c = Config::from_toml("[plate]\nby_nm = 70.0\n[sweep]\nbins = 10\n").unwrap();
    assert_eq!(c.plate.by_nm, 70.0);
    assert_eq!(c.plate.bx_nm, Config::default().plate.bx_nm);
    assert_eq!(c.sweep.bins, 10);
    assert_eq!(c.ring, Config::default().ring);
}

#[test]
fn unknown_key_is_refused_with_its_line() {
    let e = Config::from_toml("[plate]\nbx_nm = 1.0\nbogus_key = 3\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bogus_key") && e.contains("line 3"), "{e}");
    let e = Config::from_toml("[nonsense]\n").unwrap_err().to_string();
    assert!(e.contains("nonsense"), "{e}");
}

#[test]
fn bad_values_name_the_parameter() {
    for (text, name) in [
        ("[plate]\nrho_h_kg_m2 = -1.0\n", "plate.rho_h_kg_m2"),
        ("[ring]\nkr_n_m3 = nan\n", "ring.kr_n_m3"),
        ("[plate]\neta_s = -0.1\n", "plate.eta_s"),
        ("[sweep]\nfmin_hz = 100.0\nfmax_hz = 50.0\n", "fmax"),
        ("[sweep]\nbins = 0\n", "bins"),
        ("[sweep]\nlog = true\n", "fmin"),
        (
            "[points]\nplate_drive_y_m = 0.5\n",
            "points.plate_drive.y_m",
        ),
        ("[truncation]\nplate_n_max = 0\n", "truncation.plate_n_max"),
    ] {
        let c = Config::from_toml(text).unwrap();
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains(name), "{text:?}: {e}");
    }
}
