//! The full car's tracks (model/road/tracks.rs) against docs/full-car.md#roads: with the same
//! road on both sides they are the half car's road bit for bit; the sine's right track is the
//! left delayed by d = λ·φ_LR/(2π); the ISO right track is the right seed's realisation, with
//! the class's variance; the events of the four tyres; a bad phase refused; no allocation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::{PI, TAU};
use MRBDHalfCar::error::Error;
use MRBDHalfCar::model::parameters::RoadProfile;
use MRBDHalfCar::model::road::bump::Bump;
use MRBDHalfCar::model::road::iso8608::{Iso8608, IsoParameters, N0};
use MRBDHalfCar::model::road::tracks::{BumpSides, Pieces4, TrackSettings, Tracks};
use MRBDHalfCar::model::road::{Road, RoadPoint};
use MRBDHalfCar::model::ModelParameters;

struct Counting;

thread_local! {
    // `const` and Drop-free: reachable from inside the allocator at any time.
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The half car's parameters for `profile` (the ISO road at 60 km/h, where it has its table).
fn half_car(profile: RoadProfile) -> ModelParameters {
    let kmh = if profile == RoadProfile::Iso8608 { 60.0 } else { 20.0 };
    ModelParameters {
        road_profile: profile,
        speed: kmh / 3.6,
        ..Default::default()
    }
}

/// The tracks' settings from the half car's, with the full car's own three.
fn settings(p: &ModelParameters, phase: f64, seed_right: u64, sides: BumpSides) -> TrackSettings {
    TrackSettings {
        profile: p.road_profile,
        amplitude: p.road_amplitude,
        wavelength: p.road_wavelength,
        phase_left_right: phase,
        iso: IsoParameters {
            roughness: p.iso_gd0_in_use(),
            waviness: p.iso_waviness,
            n_min: p.iso_n_min,
            n_max: p.iso_n_max,
            seed: u64::try_from(p.iso_seed).unwrap(),
        },
        iso_seed_right: seed_right,
        bump: Bump {
            height: p.bump_height,
            length: p.bump_length,
            position: p.bump_position,
            shape: p.bump_shape,
        },
        bump_sides: sides,
        speed: p.speed,
        wheelbase: p.vehicle.wheelbase(),
    }
}

fn bits(p: RoadPoint) -> (u64, u64) {
    (p.z.to_bits(), p.v.to_bits())
}

/// 2 000 times over [0, 4] s, irregularly spaced (a golden-ratio jitter on a 2 ms step).
fn times() -> impl Iterator<Item = f64> {
    (0..2000).map(|i| (i as f64 + (i as f64 * 0.618_033_988_749_895) % 1.0) * 2e-3)
}

#[test]
fn the_same_road_on_both_sides_is_the_half_car_bit_for_bit() {
    for profile in [RoadProfile::Sine, RoadProfile::Iso8608, RoadProfile::Bump] {
        let p = half_car(profile);
        let seed = u64::try_from(p.iso_seed).unwrap();
        let tracks = Tracks::new(&settings(&p, 0.0, seed, BumpSides::Both)).unwrap();
        let road = p.road();
        let mut on_road = 0;
        for t in times() {
            let [front, rear] = road.pieces_at(t);
            let pieces = tracks.pieces_at(t);
            assert_eq!(pieces, [front, front, rear, rear], "{profile:?} at {t} s");
            let [f, r] = road.both(t, [front, rear]);
            let points = tracks.points(t, pieces);
            assert_eq!(points.map(bits), [f, f, r, r].map(bits), "{profile:?} at {t} s");
            on_road += usize::from(r.z != 0.0);
        }
        // The rear tyres are on the road (or the bump) for part of the run.
        assert!(on_road > 10, "{profile:?}: {on_road}");
        // Each event of the half car, once per side, left first.
        let (half, n) = road.events();
        let (events, count) = tracks.events();
        assert_eq!(count, 2 * n);
        for (i, e) in half[..n].iter().enumerate() {
            for side in 0..2 {
                let both = events[2 * i + side];
                assert_eq!((both.time, both.tyre, both.what), (e.time, 2 * e.tyre + side, e.what));
            }
        }
        assert_eq!(tracks.initial_pieces(), tracks.pieces_at(0.0));
    }
}

#[test]
fn the_right_sine_is_the_left_one_delayed_by_the_phase() {
    let p = half_car(RoadProfile::Sine);
    let tracks = Tracks::new(&settings(&p, PI / 2.0, 2, BumpSides::Both)).unwrap();
    let (v, l) = (p.speed, p.vehicle.wheelbase());
    let d = p.road_wavelength / 4.0;
    assert_eq!(tracks.right_delay(), d);
    let lag = d / v;
    let (events, n) = tracks.events();
    let near_event = |t: f64| {
        events[..n]
            .iter()
            .any(|e| (e.time - t).abs() < 1e-9 || (e.time - t + lag).abs() < 1e-9)
    };
    let (mut dz, mut dv, mut compared) = (0.0f64, 0.0f64, 0);
    for t in times().filter(|&t| !near_event(t)) {
        let now = tracks.points(t, tracks.pieces_at(t));
        if t < lag {
            assert_eq!(
                [now[1], now[3]],
                [RoadPoint::default(); 2],
                "the right track is flat at {t} s"
            );
            continue;
        }
        let before = tracks.points(t - lag, tracks.pieces_at(t - lag));
        for (right, left) in [(1, 0), (3, 2)] {
            dz = dz.max((now[right].z - before[left].z).abs());
            dv = dv.max((now[right].v - before[left].v).abs());
        }
        compared += 1;
        // The rear tyres: L/v behind the front ones of their side.
        if t > (l + d) / v {
            assert!(now[3].z != 0.0 && now[2].z != 0.0);
        }
    }
    // Measured: 5.0e-16 m, 8.7e-15 m/s over 22 m (the rounding of v·t − d against v·(t − d/v),
    // an ulp of x times the slope); 10x.
    println!("right vs left delayed: {dz:e} m, {dv:e} m/s over {compared} times");
    assert!(compared > 1500 && dz <= 5e-15 && dv <= 1e-13, "{dz:e} m, {dv:e} m/s");
    // Its rate is the time derivative of its height.
    let (t, h) = (1.234, 1e-6);
    let z = |t: f64| tracks.points(t, tracks.pieces_at(t))[1].z;
    let numeric = (z(t + h) - z(t - h)) / (2.0 * h);
    let rate = tracks.points(t, tracks.pieces_at(t))[1].v;
    // Measured: 4.4e-11 m/s (of 0.6 m/s: the central difference's rounding); 10x.
    assert!((numeric - rate).abs() < 5e-10, "{numeric} vs {rate}");
}

#[test]
fn the_right_iso_road_is_the_right_seeds_realisation_with_the_class_variance() {
    let p = half_car(RoadProfile::Iso8608);
    let s = settings(&p, 0.0, 2, BumpSides::Both);
    let tracks = Tracks::new(&s).unwrap();
    let v = p.speed;
    // The right track is an Iso8608 road of the right seed, bit for bit.
    let right = Iso8608::new(&IsoParameters { seed: 2, ..s.iso }, s.wheelbase, v);
    for t in times() {
        let pieces = tracks.pieces_at(t);
        let [_, fr, _, rr] = tracks.points(t, pieces);
        let [f, r] = right.both(v * t, pieces[3] > 0);
        assert_eq!(
            [fr, rr].map(bits),
            [f, r].map(|p| bits(RoadPoint { z: p.z, v: p.slope * v }))
        );
    }
    // Over 20 km (220 of the longest wavelengths), every 0.25 m: the variance of each track is
    // the class's in the band, G_d(n0) n0² (1/n_min − 1/n_max), and the two are uncorrelated.
    let expected = s.iso.roughness * N0 * N0 * (1.0 / s.iso.n_min - 1.0 / s.iso.n_max);
    let n = 80_000;
    let (mut sum, mut square, mut product) = ([0.0; 2], [0.0; 2], 0.0);
    let mut pieces: Pieces4 = [1, 1, 1, 1];
    for i in 0..n {
        let t = (s.wheelbase + 0.125 + 0.25 * i as f64) / v;
        if i == 0 {
            pieces = tracks.pieces_at(t);
        }
        let z = tracks.points(t, pieces).map(|p| p.z);
        for side in 0..2 {
            sum[side] += z[side];
            square[side] += z[side] * z[side];
        }
        product += z[0] * z[1];
    }
    let nf = n as f64;
    let variance = [0, 1].map(|side| square[side] / nf - (sum[side] / nf).powi(2));
    let covariance = product / nf - sum[0] * sum[1] / (nf * nf);
    let correlation = covariance / (variance[0] * variance[1]).sqrt();
    let ratio = variance.map(|var| var / expected);
    // Measured: variance ratios 0.993 (left) and 0.997 (right), correlation 0.150 (the longest
    // waves dominate the sample's scatter; one road would give 1); a cheap check: 10 %, 0.5.
    println!("variance / class: {ratio:?}, correlation {correlation:.3}, class {expected:e} m2");
    assert!(ratio.iter().all(|r| (r - 1.0).abs() < 0.1), "{ratio:?}");
    assert!(correlation.abs() < 0.5, "{correlation}");
}

/// (time·v, corner, what) of each event.
fn events(tracks: &Tracks, v: f64) -> Vec<(f64, usize, &'static str)> {
    let (events, n) = tracks.events();
    events[..n].iter().map(|e| (e.time * v, e.tyre, e.what)).collect()
}

/// Replaying the events from the initial pieces gives `pieces_at` between them and after the last.
fn assert_pieces_follow_the_events(tracks: &Tracks) {
    let (events, n) = tracks.events();
    let mut pieces = tracks.initial_pieces();
    for i in 0..n {
        pieces[events[i].tyre] += 1;
        let next = if i + 1 < n {
            events[i + 1].time
        } else {
            events[i].time + 1.0
        };
        if next > events[i].time {
            let between = 0.5 * (events[i].time + next);
            assert_eq!(tracks.pieces_at(between), pieces, "after event {i}");
        }
    }
}

#[test]
fn each_tyre_meets_each_breakpoint_of_its_track_in_time_and_corner_order() {
    let entry = "reached the road";
    // The sine, φ_LR = π/2: the front-left tyre starts on the road (t = 0, the start), the others
    // reach it at d/v, L/v and (L + d)/v.
    let p = half_car(RoadProfile::Sine);
    let (v, l) = (p.speed, p.vehicle.wheelbase());
    let d = 0.5;
    let tracks = Tracks::new(&settings(&p, PI / 2.0, 2, BumpSides::Both)).unwrap();
    assert_eq!(tracks.initial_pieces(), [1, 0, 0, 0]);
    let (list, n) = tracks.events();
    let times: Vec<(f64, usize)> = list[..n].iter().map(|e| (e.time, e.tyre)).collect();
    assert_eq!(times, [(d / v, 1), (l / v, 2), ((d + l) / v, 3)]);
    assert!(list[..n].iter().all(|e| e.what == entry));
    assert_eq!(list[2].tyre_name(), "rearRight");
    assert_pieces_follow_the_events(&tracks);
    // φ_LR = 0: the rear tyres together, left first.
    let tracks = Tracks::new(&settings(&p, 0.0, 2, BumpSides::Both)).unwrap();
    assert_eq!(tracks.initial_pieces(), [1, 1, 0, 0]);
    assert_eq!(events(&tracks, v), [(l, 2, entry), (l, 3, entry)]);
    // The bump (5 m … 5.5 m): eight on both sides, four on one.
    let p = half_car(RoadProfile::Bump);
    let (v, l) = (p.speed, p.vehicle.wheelbase());
    let (on, off) = ("reached the bump", "left the bump");
    let at = |sides| {
        let tracks = Tracks::new(&settings(&p, 0.0, 2, sides)).unwrap();
        assert_eq!(tracks.initial_pieces(), [0; 4]);
        assert_pieces_follow_the_events(&tracks);
        events(&tracks, v)
            .into_iter()
            .map(|(x, tyre, what)| ((x * 1e12).round() / 1e12, tyre, what))
            .collect::<Vec<_>>()
    };
    let (a, b) = (5.0, 5.5);
    let both = [
        (a, 0, on),
        (a, 1, on),
        (b, 0, off),
        (b, 1, off),
        (a + l, 2, on),
        (a + l, 3, on),
        (b + l, 2, off),
        (b + l, 3, off),
    ];
    assert_eq!(at(BumpSides::Both), both);
    let side = |corners: [usize; 2]| both.into_iter().filter(|e| corners.contains(&e.1)).collect::<Vec<_>>();
    assert_eq!(at(BumpSides::Left), side([0, 2]));
    assert_eq!(at(BumpSides::Right), side([1, 3]));
    // The flat side stays flat.
    let tracks = Tracks::new(&settings(&p, 0.0, 2, BumpSides::Left)).unwrap();
    let t = (a + 0.25) / v;
    let points = tracks.points(t, tracks.pieces_at(t));
    assert!(points[0].z > 0.09 && points[1] == RoadPoint::default());
    assert!(tracks.left().is_some() && tracks.right().is_none());
    // At standstill: no events and no road motion, whatever the profile and sides.
    for profile in [RoadProfile::Sine, RoadProfile::Iso8608, RoadProfile::Bump] {
        for sides in [BumpSides::Both, BumpSides::Left, BumpSides::Right] {
            let still = ModelParameters {
                speed: 0.0,
                ..half_car(profile)
            };
            let tracks = Tracks::new(&settings(&still, 1.0, 2, sides)).unwrap();
            assert_eq!(tracks.events().1, 0, "{profile:?}");
            let points = tracks.points(3.0, tracks.pieces_at(3.0));
            // The random road starts at 0 to rounding (1.4e-17 m).
            assert!(
                points.iter().all(|p| p.z.abs() < 1e-15 && p.v == 0.0),
                "{profile:?}: {points:?}"
            );
        }
    }
}

#[test]
fn a_phase_outside_zero_to_two_pi_is_refused() {
    let p = half_car(RoadProfile::Sine);
    for phase in [TAU, -0.1, 7.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match Tracks::new(&settings(&p, phase, 2, BumpSides::Both)) {
            Err(Error::PhaseLeftRight(got)) => assert_eq!(got.to_bits(), phase.to_bits()),
            other => panic!("phase {phase}: {other:?}"),
        }
    }
    let message = Tracks::new(&settings(&p, TAU, 2, BumpSides::Both))
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "road.phaseLeftRight = 6.283185307179586 rad is outside [0, 2 pi)"
    );
    for phase in [0.0, PI, TAU.next_down()] {
        let tracks = Tracks::new(&settings(&p, phase, 2, BumpSides::Both)).unwrap();
        assert!(tracks.right_delay() >= 0.0 && tracks.right_delay() < p.road_wavelength);
    }
}

#[test]
fn evaluating_the_tracks_does_not_allocate() {
    let mut all: Vec<Tracks> = vec![];
    for profile in [RoadProfile::Sine, RoadProfile::Iso8608, RoadProfile::Bump] {
        let p = half_car(profile);
        all.push(Tracks::new(&settings(&p, 1.0, 2, BumpSides::Both)).unwrap());
    }
    let before = ALLOCATIONS.with(Cell::get);
    let mut sum = 0.0;
    for tracks in &all {
        for t in times() {
            let pieces = tracks.pieces_at(t);
            sum += tracks.points(t, pieces).iter().map(|p| p.z + p.v).sum::<f64>();
        }
        sum += tracks.events().1 as f64;
    }
    let allocated = ALLOCATIONS.with(Cell::get) - before;
    assert!(sum.is_finite());
    assert_eq!(allocated, 0);
}

/// The half car's road is untouched: its fast paths (`Road::both`) are what the left track reads.
#[test]
fn the_left_track_is_the_half_cars_road() {
    for profile in [RoadProfile::Sine, RoadProfile::Iso8608, RoadProfile::Bump] {
        let p = half_car(profile);
        let tracks = Tracks::new(&settings(&p, 1.0, 2, BumpSides::Both)).unwrap();
        let road: &Road = tracks.left().unwrap();
        assert_eq!(road, &p.road(), "{profile:?}");
    }
}
