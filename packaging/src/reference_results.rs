//! Reference results inside the FMU (FMI-LS-REF, as the Reference FMUs ship
//! them): the independent reference's outputs of the default experiment and
//! a manifest naming them.

use std::path::Path;

const FOLDER: &str = "extra/org.fmi-standard.fmi-ls-ref";

fn manifest(csv_name: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
    fmi-ls:fmi-ls-version="1.0.0-alpha.1"
    fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">
  <Related source="{csv_name}" role="reference" type="text/csv"
      description="Outputs of the DefaultExperiment (0 to 20 s, all parameters at their start values) sampled every 10 ms, computed by the project's independent Python reference (scipy DOP853, rtol 1e-11), not by this FMU"/>
</fmiReferences>
"#
    )
}

pub fn entries(dir: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let name = format!("{}_out.csv", model_description::MODEL_IDENTIFIER);
    let path = dir.join(&name);
    let csv = std::fs::read(&path)
        .map_err(|e| format!("reading {} (made by mrbd-reference-results): {e}", path.display()))?;
    Ok(vec![
        (format!("{FOLDER}/fmi-ls-manifest.xml"), manifest(&name).into_bytes()),
        (format!("{FOLDER}/{name}"), csv),
    ])
}
