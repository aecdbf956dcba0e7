//! The keywords of the calls: how a library parameter (a parameter-file
//! key, an option's name) is spelt in a message to a Python caller. One
//! home for every spelling the binding makes.

/// A parameter of the library as its keyword (see
/// [`tiresweep::error::Spell`]).
pub(crate) fn spell(param: &str) -> String {
    // A truncation option as the parameter file's table names it
    // (`truncation.plate_n_max`) is the same keyword.
    let key = param.strip_prefix("truncation.").unwrap_or(param);
    match key {
        "plate_m_max" => "m_max".into(),
        "plate_n_max" | "ring_n_max" => "n_max".into(),
        "plate_n_tol" => "n_tol".into(),
        "m_list" => "m".into(),
        "n_list" => "n".into(),
        "y" => "y_m".into(),
        "speed" => "speed_km_h".into(),
        _ => param.into(),
    }
}

/// A parameter as the call's keyword where it is one: the truncation keys
/// ([`spell`]), the rolling tire's (`rolling.speed_km_h` is `speed_km_h`),
/// the fit's options (`fit.starts` is `starts`)
/// and the points (`points.plate_drive.y_m` is `drive`); other names (the
/// models' parameters, `plate.rho_h_kg_m2`) as they are.
pub(crate) fn keyword(name: &str) -> String {
    let spelled = spell(name);
    if spelled != name {
        return spelled;
    }
    if let Some(k) = name.strip_prefix("rolling.") {
        if ["speed_km_h", "hoop_fraction", "sensor"].contains(&k) {
            return k.to_string();
        }
    }
    if let Some(k) = name.strip_prefix("fit.") {
        if ["free", "starts", "fmin_hz", "fmax_hz"].contains(&k) {
            return k.to_string();
        }
    }
    if let Some(point) = name.strip_prefix("points.") {
        let head = point.split('.').next().unwrap_or(point);
        let word = match head {
            "plate_drive" => Some("drive"),
            "plate_resp" => Some("resp"),
            "ring_drive_deg" => Some("drive_deg"),
            "ring_resp_deg" => Some("resp_deg"),
            _ => None,
        };
        if let Some(w) = word {
            return w.to_string();
        }
    }
    name.to_string()
}

/// The parameter file's truncation keys, each a keyword of the calls.
const TRUNCATION_KEYS: [&str; 4] = ["plate_m_max", "plate_n_max", "plate_n_tol", "ring_n_max"];

/// `reason` with each truncation key of the parameter file
/// (`truncation.plate_n_max`) spelt as the call's keyword (`n_max`).
pub(crate) fn truncation_keys(reason: String) -> String {
    TRUNCATION_KEYS.iter().fold(reason, |r, k| {
        r.replace(&format!("truncation.{k}"), &spell(k))
    })
}
