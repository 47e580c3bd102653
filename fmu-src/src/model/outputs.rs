//! Everything the FMU reports at one instant, as one struct.

/// Everything the FMU reports at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs<T = f64> {
    /// Battery CG: displacement [m], velocity [m/s], acceleration [m/s²],
    /// pitch [rad], pitch rate [rad/s], pitch acceleration [rad/s²].
    pub battery: [T; 6],
    /// Chassis CG, the same six.
    pub chassis: [T; 6],
    /// Front and rear wheel displacement [m], velocity [m/s], acceleration [m/s²].
    pub wheel: [T; 6],
    /// Road height under the front and rear tyre [m].
    pub road: [T; 2],
    /// Its time derivative [m/s], the road velocity in the tyre forces.
    pub road_rate: [T; 2],
    /// Each tyre's static load plus its unfloored dynamic force [N] (the event indicators).
    pub contact_indicator: [T; 2],
    pub mount_deflection: [T; 2],
    pub mount_deflection_rate: [T; 2],
    /// Force on the battery, upward [N] (bolt reactions when bolted).
    pub mount_force: [T; 2],
    pub mount_current: [T; 2],
    pub mount_power: T,
    pub mount_energy: T,
    /// Sliding surface [m/s] and demanded total mount force [N].
    pub control: [T; 2],
    /// Commanded coil currents [A].
    pub current_command: [T; 2],
    /// Force [N] and nose-down moment [N·m] of the pack on the chassis.
    pub pack: [T; 2],
    /// The controller's states ρ̂, ĝ₁…ĝ₄ and the two coil currents, and
    /// their time derivatives.
    pub controller: [T; 7],
    pub controller_rates: [T; 7],
    // The full car's own (model/full_car.rs; corners in the order front-left, front-right,
    // rear-left, rear-right). It reports `battery`, `chassis`, `mount_power`, `mount_energy`,
    // `control` and the estimates `controller[0..5]` as the half car does.
    /// Chassis and battery roll [rad], roll rate [rad/s], roll acceleration [rad/s²].
    pub chassis_roll: [T; 3],
    pub battery_roll: [T; 3],
    /// Each wheel's displacement [m], then velocity [m/s], then acceleration [m/s²].
    pub wheel4: [T; 12],
    /// Road height [m] and its rate [m/s] under each tyre.
    pub road4: [T; 4],
    pub road_rate4: [T; 4],
    pub contact_indicator4: [T; 4],
    /// Each pad's deflection [m], rate [m/s], force on the battery [N] (the bolt reaction
    /// when bolted), coil current [A] and command [A].
    pub pad_deflection: [T; 4],
    pub pad_deflection_rate: [T; 4],
    pub pad_force: [T; 4],
    pub pad_current: [T; 4],
    pub pad_command: [T; 4],
    /// The four coil-current states [A] and their rates [A/s].
    pub coil: [T; 4],
    pub coil_rates: [T; 4],
    /// Each pad's chassis attachment point: position [m], then velocity [m/s].
    pub attachment: [T; 8],
    /// Force of each pad on the chassis at its attachment point, upward [N].
    pub pad_load: [T; 4],
}

impl<T: Copy> Outputs<T> {
    /// Field by field `f(self, other)`: finite differences of all outputs at
    /// once, or the derivative parts of dual outputs.
    pub fn zip<U: Copy, V>(&self, o: &Outputs<U>, f: impl Fn(T, U) -> V) -> Outputs<V> {
        fn each<A: Copy, B: Copy, C, const K: usize>(a: [A; K], b: [B; K], f: &impl Fn(A, B) -> C) -> [C; K] {
            std::array::from_fn(|i| f(a[i], b[i]))
        }
        Outputs {
            battery: each(self.battery, o.battery, &f),
            chassis: each(self.chassis, o.chassis, &f),
            wheel: each(self.wheel, o.wheel, &f),
            road: each(self.road, o.road, &f),
            road_rate: each(self.road_rate, o.road_rate, &f),
            contact_indicator: each(self.contact_indicator, o.contact_indicator, &f),
            mount_deflection: each(self.mount_deflection, o.mount_deflection, &f),
            mount_deflection_rate: each(self.mount_deflection_rate, o.mount_deflection_rate, &f),
            mount_force: each(self.mount_force, o.mount_force, &f),
            mount_current: each(self.mount_current, o.mount_current, &f),
            mount_power: f(self.mount_power, o.mount_power),
            mount_energy: f(self.mount_energy, o.mount_energy),
            control: each(self.control, o.control, &f),
            current_command: each(self.current_command, o.current_command, &f),
            pack: each(self.pack, o.pack, &f),
            controller: each(self.controller, o.controller, &f),
            controller_rates: each(self.controller_rates, o.controller_rates, &f),
            chassis_roll: each(self.chassis_roll, o.chassis_roll, &f),
            battery_roll: each(self.battery_roll, o.battery_roll, &f),
            wheel4: each(self.wheel4, o.wheel4, &f),
            road4: each(self.road4, o.road4, &f),
            road_rate4: each(self.road_rate4, o.road_rate4, &f),
            contact_indicator4: each(self.contact_indicator4, o.contact_indicator4, &f),
            pad_deflection: each(self.pad_deflection, o.pad_deflection, &f),
            pad_deflection_rate: each(self.pad_deflection_rate, o.pad_deflection_rate, &f),
            pad_force: each(self.pad_force, o.pad_force, &f),
            pad_current: each(self.pad_current, o.pad_current, &f),
            pad_command: each(self.pad_command, o.pad_command, &f),
            coil: each(self.coil, o.coil, &f),
            coil_rates: each(self.coil_rates, o.coil_rates, &f),
            attachment: each(self.attachment, o.attachment, &f),
            pad_load: each(self.pad_load, o.pad_load, &f),
        }
    }
}

/// How many numbers one `Outputs` holds (every field is f64 or an array of f64).
pub const OUTPUT_VALUES: usize = std::mem::size_of::<Outputs>() / std::mem::size_of::<f64>();

/// A field of `Outputs`: a number or an array of them, laid out in order.
trait Flat {
    fn write(&self, out: &mut [f64], at: &mut usize);
    fn number(&mut self, at: &mut usize);
}

impl Flat for f64 {
    fn write(&self, out: &mut [f64], at: &mut usize) {
        if let Some(slot) = out.get_mut(*at) {
            *slot = *self;
        }
        *at += 1;
    }
    fn number(&mut self, at: &mut usize) {
        *self = *at as f64;
        *at += 1;
    }
}

impl<const K: usize> Flat for [f64; K] {
    fn write(&self, out: &mut [f64], at: &mut usize) {
        if let Some(slots) = out.get_mut(*at..*at + K) {
            slots.copy_from_slice(self);
        }
        *at += K;
    }
    fn number(&mut self, at: &mut usize) {
        for v in self.iter_mut() {
            v.number(at);
        }
    }
}

/// Every field once, in one order: the flat layout of the instance's cache. The half car's
/// fields (and those both cars report) come first, the full car's own after them: a half-car
/// instance copies only the first part.
macro_rules! flat_layout {
    (both: [$($field:ident),* $(,)?], full: [$($full:ident),* $(,)?]) => {
        impl Outputs {
            /// All values in the flat layout, so that a read is one index; the full car's own
            /// fields only with `full` (a half car never fills or reads them).
            pub fn flatten(&self, out: &mut [f64; OUTPUT_VALUES], full: bool) {
                let mut at = 0;
                $( Flat::write(&self.$field, out, &mut at); )*
                if full {
                    $( Flat::write(&self.$full, out, &mut at); )*
                }
            }

            /// Outputs whose every value is its own position in the flat layout:
            /// reading a field from it gives that field's index.
            pub fn numbered() -> Self {
                let mut o = Self::default();
                let mut at = 0;
                $( Flat::number(&mut o.$field, &mut at); )*
                $( Flat::number(&mut o.$full, &mut at); )*
                o
            }
        }
    };
}

flat_layout!(
    both: [
        battery,
        chassis,
        wheel,
        road,
        road_rate,
        contact_indicator,
        mount_deflection,
        mount_deflection_rate,
        mount_force,
        mount_current,
        mount_power,
        mount_energy,
        control,
        current_command,
        pack,
        controller,
        controller_rates,
    ],
    full: [
        chassis_roll,
        battery_roll,
        wheel4,
        road4,
        road_rate4,
        contact_indicator4,
        pad_deflection,
        pad_deflection_rate,
        pad_force,
        pad_current,
        pad_command,
        coil,
        coil_rates,
        attachment,
        pad_load,
    ]
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flat_layout_covers_every_value_once() {
        let numbered = Outputs::numbered();
        let mut flat = [f64::NAN; OUTPUT_VALUES];
        numbered.flatten(&mut flat, true);
        // Every position holds its own index: none skipped, none twice, none past the end.
        for (k, v) in flat.iter().enumerate() {
            assert_eq!(*v, k as f64);
        }
    }
}
