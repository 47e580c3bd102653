//! No silent no-ops: at the end of initialisation, a parameter that the chosen
//! configuration does not use but that was set away from its start value is named in
//! a warning, with why it has no effect; so is a standstill on an internal road.

use crate::binding;
use crate::model::control::{Adaptation, ControlMode};
use crate::model::half_car::Subsystem;
use crate::model::parameters::{RoadProfile, ISO_CLASS_CUSTOM};
use crate::model::{ModelParameters, Mount};
use model_description::{ModelInterface, Var};

/// Why parameter `var` has no effect with the parameters `p`, if it has none.
pub fn why_unused(var: Var, p: &ModelParameters) -> Option<&'static str> {
    let internal_road = !p.external_road && p.subsystem != Subsystem::Pack;
    let profile = |want: RoadProfile| internal_road && p.road_profile == want;
    let pads = p.mount == Mount::Mre && p.subsystem != Subsystem::Body;
    match var {
        Var::RoadProfile if !internal_road => Some("the road comes from the road.* inputs (road.source = external)"),
        Var::RoadAmplitude | Var::RoadWavelength if !profile(RoadProfile::Sine) => {
            Some("the road is not the sine (road.profile or road.source)")
        }
        Var::RoadIsoClass | Var::RoadIsoWaviness | Var::RoadIsoNMin | Var::RoadIsoNMax | Var::RoadIsoSeed
            if !profile(RoadProfile::Iso8608) =>
        {
            Some("the road is not the ISO 8608 random road (road.profile or road.source)")
        }
        Var::RoadIsoGd0 if !profile(RoadProfile::Iso8608) => {
            Some("the road is not the ISO 8608 random road (road.profile or road.source)")
        }
        Var::RoadIsoGd0 if p.iso_class != ISO_CLASS_CUSTOM => Some("road.iso.class is not custom"),
        Var::RoadBumpHeight | Var::RoadBumpLength | Var::RoadBumpPosition | Var::RoadBumpShape
            if !profile(RoadProfile::Bump) =>
        {
            Some("the road is not the bump (road.profile or road.source)")
        }
        Var::Current | Var::MreParameterSet | Var::MreNPad | Var::MreRangeFactor | Var::ControlMode if !pads => {
            Some("the battery is bolted (mount = bolted)")
        }
        Var::Current if p.control != ControlMode::Passive => {
            Some("the coil currents come from the controller or the inputs (control.mode is not passive)")
        }
        Var::ControlLambda
        | Var::ControlK
        | Var::ControlGamma
        | Var::ControlBoundaryLayer
        | Var::ControlSigma1
        | Var::ControlSigma2
        | Var::ControlInitialMassRatio
        | Var::ControlEpsilonH
        | Var::ControlAdaptation
        | Var::ControlLeakage
            if !pads || p.control != ControlMode::SemiActive =>
        {
            Some("the semi-active controller is not in use (control.mode or mount)")
        }
        Var::ControlLeakage if p.gains.adaptation == Adaptation::Paper => {
            Some("the paper's adaptation has no leakage (control.adaptation = paper)")
        }
        Var::ControlCoilTimeConstant if !pads || p.control == ControlMode::Passive => {
            Some("the coils have no lag in passive mode (control.mode or mount)")
        }
        _ => None,
    }
}

/// The warnings for parameters of `model` set away from their start value without effect.
pub fn unused_parameter_warnings(model: &ModelInterface, p: &ModelParameters) -> Vec<String> {
    let mut p_read = p.clone();
    model
        .variables
        .iter()
        .filter(|v| v.is_parameter())
        .filter_map(|v| {
            let why = why_unused(v.var, p)?;
            let value = match binding::real_parameter(&mut p_read, v.var) {
                Some(x) => *x,
                None => f64::from(binding::integer_parameter(p, v.var)?),
            };
            let start = v.start?;
            (value != start).then(|| {
                format!(
                    "{} = {value} is set (start value {start}) but has no effect: {why}",
                    v.name
                )
            })
        })
        .collect()
}

/// The warning for a standstill on an internal road: nothing excites the model.
pub fn standstill_warning(p: &ModelParameters) -> Option<&'static str> {
    let internal_road = !p.external_road && p.subsystem != Subsystem::Pack;
    (internal_road && p.speed == 0.0).then_some(
        "speed = 0 on the internal road: the tyres stand at the road's start, nothing excites the model and \
         every output stays at rest",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::HALF_CAR;

    fn warnings(p: &ModelParameters) -> Vec<String> {
        unused_parameter_warnings(&HALF_CAR, p)
    }

    #[test]
    fn the_defaults_say_nothing() {
        assert!(warnings(&ModelParameters::default()).is_empty());
        assert!(standstill_warning(&ModelParameters::default()).is_none());
    }

    #[test]
    fn a_bump_on_the_sine_road_is_named() {
        let p = ModelParameters {
            bump_height: 0.2,
            ..Default::default()
        };
        let w = warnings(&p);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].starts_with("road.bump.height = 0.2 is set"), "{}", w[0]);
        // Used with the bump road: silent.
        let p = ModelParameters {
            road_profile: RoadProfile::Bump,
            ..p
        };
        assert!(warnings(&p).is_empty());
    }

    #[test]
    fn gains_in_passive_mode_and_current_with_the_bolted_pack_are_named() {
        let p = ModelParameters {
            current: 1.0,
            mount: Mount::Bolted,
            ..Default::default()
        };
        let w = warnings(&p);
        assert!(w.len() == 1 && w[0].contains("mount = bolted"), "{w:?}");
        let mut p = ModelParameters::default();
        p.gains.k = 20.0;
        let w = warnings(&p);
        assert!(w.len() == 1 && w[0].starts_with("control.k = 20"), "{w:?}");
        p.control = ControlMode::SemiActive;
        assert!(warnings(&p).is_empty());
        // The leakage rate acts only with the leakage law.
        p.gains.leakage = 0.5;
        let w = warnings(&p);
        assert!(w.len() == 1 && w[0].starts_with("control.leakage = 0.5"), "{w:?}");
        p.gains.adaptation = Adaptation::Leakage;
        assert!(warnings(&p).is_empty());
    }

    #[test]
    fn a_standstill_on_the_internal_road_is_named() {
        let p = ModelParameters {
            speed: 0.0,
            ..Default::default()
        };
        assert!(standstill_warning(&p).is_some());
        let p = ModelParameters {
            external_road: true,
            ..p
        };
        assert!(standstill_warning(&p).is_none());
    }
}
