//! The linear analysis: modes, damping ratios and transmissibility.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use MRBDHalfCar::model::linear::{transmissibility, LinearModel};
use MRBDHalfCar::model::{ModelParameters, Mount, MreCoefficients};

#[test]
fn modes_are_ascending_positive_and_mass_normalised() {
    for mount in [Mount::Bolted, Mount::Mre] {
        let car = ModelParameters {
            mount,
            ..Default::default()
        }
        .half_car();
        let lin = LinearModel::new(&car);
        let modes = lin.modes().unwrap();
        assert_eq!(modes.len(), if mount == Mount::Mre { 6 } else { 4 });
        for pair in modes.windows(2) {
            assert!(pair[0].frequency <= pair[1].frequency);
        }
        for m in &modes {
            assert!(m.frequency > 0.1 && m.frequency < 50.0, "{}", m.frequency);
            assert!(m.damping_ratio > 0.0 && m.damping_ratio < 1.0, "{}", m.damping_ratio);
            // φᵀ M φ = 1 and φᵀ K φ = ω².
            let mass = (m.shape.transpose() * &lin.mass * &m.shape)[(0, 0)];
            let stiffness = (m.shape.transpose() * &lin.stiffness * &m.shape)[(0, 0)];
            let omega = 2.0 * std::f64::consts::PI * m.frequency;
            // Measured: 1.2e-15 and 5.4e-14 at worst.
            assert!((mass - 1.0).abs() < 1.2e-14 && (stiffness / (omega * omega) - 1.0).abs() < 5e-13);
        }
    }
}

#[test]
fn very_stiff_mounts_give_the_bolted_modes() {
    let bolted = ModelParameters {
        mount: Mount::Bolted,
        ..Default::default()
    }
    .half_car();
    let mut stiff = ModelParameters::default().half_car();
    // 1e10 N/m per mount, no field stiffening; the bolted battery sits midway
    // between the mounts, as r_1 = r_2 puts it on the MRE mounts too.
    let pad = MreCoefficients {
        k0: 1e10 / stiff.n_pad,
        c0: 0.0,
        alpha: 0.0,
        beta: 1.0,
    };
    stiff.mre = [pad, pad];
    let b = LinearModel::new(&bolted).modes().unwrap();
    let s = LinearModel::new(&stiff).modes().unwrap();
    for i in 0..4 {
        let rel = (s[i].frequency - b[i].frequency).abs() / b[i].frequency;
        // Measured: at most 7.3e-4 (the mounts' 1e10 N/m are finite).
        assert!(
            rel < 2e-3,
            "mode {}: stiff {} Hz, bolted {} Hz",
            i + 1,
            s[i].frequency,
            b[i].frequency
        );
    }
    assert!(s[4].frequency > 500.0, "{}", s[4].frequency);
}

#[test]
fn transmissibility_tends_to_one_over_root_two_and_falls_at_high_frequency_bolted_and_mre() {
    for mount in [Mount::Bolted, Mount::Mre] {
        let car = ModelParameters {
            mount,
            ..Default::default()
        }
        .half_car();
        let (road, wheel) = transmissibility(&car, 1e-3).unwrap();
        // Measured: 1.3e-6 (road) and 1.1e-6 (wheel) at 1 mHz.
        assert!((road - 0.5f64.sqrt()).abs() < 1e-5, "{road}");
        // At low frequency the wheels follow the road, so both references agree.
        assert!((wheel - 0.5f64.sqrt()).abs() < 1e-5, "{wheel}");
        let (high, _) = transmissibility(&car, 50.0).unwrap();
        // Measured at 50 Hz: 3.1e-4 (MRE) and 3.2e-5 (bolted).
        assert!(high < 3e-3, "{mount:?}: {high}");
    }
}
