//! Computes each FMU's GUID and FMI 3.0 instantiation token from the variable
//! table at build time, so that fmi2Instantiate compares with a constant
//! instead of hashing the interface on every call (and no cached String
//! outlives dlclose).

use std::path::PathBuf;

fn main() -> Result<(), String> {
    // The fitted MRE values change the GUID (modelDescription/build.rs).
    println!("cargo:rerun-if-env-changed=MRBD_MRE_PARAMS");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?).join("guids.rs");
    let guid = model_description::guid::guid;
    let text = format!(
        "pub const HALF_CAR: &str = {:?};\npub const PACK: &str = {:?};\npub const BODY: &str = {:?};\n\
         pub const FULL_CAR: &str = {:?};\npub const PACK4: &str = {:?};\npub const FULL_BODY: &str = {:?};\n",
        guid(&model_description::HALF_CAR),
        guid(&model_description::PACK),
        guid(&model_description::BODY),
        guid(&model_description::FULL_CAR),
        guid(&model_description::PACK4),
        guid(&model_description::FULL_BODY)
    ) + &format!(
        "pub const TOKENS: [&str; {}] = {:?};\n",
        model_description::N_MODELS,
        model_description::MODELS.map(model_description::guid::instantiation_token)
    );
    std::fs::write(&out, text).map_err(|e| format!("writing {}: {e}", out.display()))
}
