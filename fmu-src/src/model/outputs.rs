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
        }
    }
}
