//! The paper's genetic algorithm (Sec. 2.3): population 100, at most 500
//! generations, binary tournament, SBX (η_c = 10, p_c = 0.8), polynomial
//! mutation (η_m = 20, p_m = 0.1 per gene), elitism, and a stop when the
//! best fitness improves by less than 1e-6 over 50 generations.
//!
//! Elitism is (μ+λ) survival, as in pymoo's GA: parents and offspring are
//! merged and the best μ distinct chromosomes survive, so the best fitness
//! never gets worse. Offspring are evaluated in parallel with rayon; all
//! random draws happen on the calling thread, so a seed fixes the run.

use crate::bounds::Bounds;
use crate::error::Error;
use crate::operators::{polynomial_mutation, sbx, Tournament};
use crate::rng::Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    pub population: usize,
    pub max_generations: usize,
    pub tournament_size: usize,
    pub eta_c: f64,
    pub p_c: f64,
    pub eta_m: f64,
    pub p_m: f64,
    /// Stop when the best fitness improves by less than this [N] ...
    pub ftol: f64,
    /// ... over this many generations. `ftol = 0` runs every generation.
    pub stall_generations: usize,
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            population: 100,
            max_generations: 500,
            tournament_size: 2,
            eta_c: 10.0,
            p_c: 0.8,
            eta_m: 20.0,
            p_m: 0.1,
            ftol: 1e-6,
            stall_generations: 50,
            seed: 0,
        }
    }
}

/// The state after one generation; generation 0 is the initial population.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Generation {
    pub generation: usize,
    pub best_rmse: f64,
    pub elapsed_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    pub best: Vec<f64>,
    pub best_fitness: f64,
    /// Generations run after the initial population.
    pub generations: usize,
    /// True when the stall criterion stopped the run before the limit.
    pub converged: bool,
    pub evaluations: usize,
    pub history: Vec<Generation>,
}

struct Individual {
    genes: Vec<f64>,
    fitness: f64,
}

fn evaluate<F: Fn(&[f64]) -> f64 + Sync>(objective: &F, chromosomes: Vec<Vec<f64>>) -> Vec<Individual> {
    chromosomes
        .into_par_iter()
        .map(|genes| {
            let f = objective(&genes);
            // A NaN fitness (overflow) must never win a comparison.
            Individual {
                fitness: if f.is_nan() { f64::INFINITY } else { f },
                genes,
            }
        })
        .collect()
}

/// Best first; of identical chromosomes only one is kept (pymoo's
/// duplicate elimination), then the best `n` survive.
fn survive(mut merged: Vec<Individual>, n: usize) -> Vec<Individual> {
    merged.sort_by(|a, b| a.fitness.total_cmp(&b.fitness));
    let mut kept: Vec<Individual> = Vec::with_capacity(n);
    for ind in merged {
        if kept.len() == n {
            break;
        }
        let duplicate = kept
            .iter()
            .rev()
            .take_while(|k| k.fitness == ind.fitness)
            .any(|k| k.genes == ind.genes);
        if !duplicate {
            kept.push(ind);
        }
    }
    kept
}

/// `population` new chromosomes. A child identical to one of its parents
/// (neither crossed nor mutated) is dropped and mating goes on, as pymoo's
/// duplicate elimination does: it would cost an evaluation and add nothing.
fn offspring(pop: &[Individual], bounds: &Bounds, s: &Settings, rng: &mut Rng) -> Vec<Vec<f64>> {
    let fitness: Vec<f64> = pop.iter().map(|i| i.fitness).collect();
    let mut tournament = Tournament::new(s.tournament_size);
    let mut children = Vec::with_capacity(s.population + 1);
    // Bounded so a degenerate population (all identical, no mutation) cannot loop forever.
    for _ in 0..100 * s.population {
        if children.len() >= s.population {
            break;
        }
        let a = &pop[tournament.select(&fitness, rng)].genes;
        let b = &pop[tournament.select(&fitness, rng)].genes;
        let (mut c1, mut c2) = if rng.uniform() < s.p_c {
            sbx(a, b, bounds, s.eta_c, rng)
        } else {
            (a.clone(), b.clone())
        };
        polynomial_mutation(&mut c1, bounds, s.eta_m, s.p_m, rng);
        polynomial_mutation(&mut c2, bounds, s.eta_m, s.p_m, rng);
        for c in [c1, c2] {
            if c != *a && c != *b {
                children.push(c);
            }
        }
    }
    children.truncate(s.population);
    children
}

pub fn check(s: &Settings, bounds: &Bounds) -> Result<(), Error> {
    if s.population < 2 {
        return Err(Error::Population(s.population));
    }
    if s.tournament_size < 1 {
        return Err(Error::Tournament);
    }
    if !(0.0..=1.0).contains(&s.p_c) || !(0.0..=1.0).contains(&s.p_m) {
        return Err(Error::Probabilities);
    }
    if s.ftol < 0.0 || s.ftol.is_nan() {
        return Err(Error::Ftol);
    }
    if bounds
        .lower
        .iter()
        .zip(&bounds.upper)
        .any(|(l, u)| l.partial_cmp(u) != Some(std::cmp::Ordering::Less))
    {
        return Err(Error::BoundsOrder(bounds.clone()));
    }
    Ok(())
}

/// Minimises `objective` over `bounds`. `progress` sees every generation.
pub fn run<F>(
    objective: F,
    bounds: &Bounds,
    s: &Settings,
    progress: &mut dyn FnMut(&Generation),
) -> Result<Outcome, Error>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    check(s, bounds)?;
    let start = Instant::now();
    let mut rng = Rng::new(s.seed);
    let initial: Vec<Vec<f64>> = (0..s.population)
        .map(|_| {
            bounds
                .lower
                .iter()
                .zip(&bounds.upper)
                .map(|(l, u)| l + rng.uniform() * (u - l))
                .collect()
        })
        .collect();
    let mut pop = survive(evaluate(&objective, initial), s.population);
    let mut evaluations = s.population;
    let mut history = vec![];
    let mut converged = false;
    for generation in 0..=s.max_generations {
        if generation > 0 {
            let children = offspring(&pop, bounds, s, &mut rng);
            evaluations += children.len();
            let mut merged = pop;
            merged.extend(evaluate(&objective, children));
            pop = survive(merged, s.population);
        }
        let best_rmse = pop.first().map_or(f64::INFINITY, |i| i.fitness);
        let g = Generation {
            generation,
            best_rmse,
            elapsed_s: start.elapsed().as_secs_f64(),
        };
        progress(&g);
        history.push(g);
        if generation >= s.stall_generations {
            let before = history[generation - s.stall_generations].best_rmse;
            if before - best_rmse < s.ftol {
                converged = generation < s.max_generations;
                break;
            }
        }
    }
    let best = pop.first().ok_or(Error::EmptyPopulation)?;
    Ok(Outcome {
        best: best.genes.clone(),
        best_fitness: best.fitness,
        generations: history.len() - 1,
        converged,
        evaluations,
        history,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(g: &[f64]) -> f64 {
        g.iter().map(|x| (x - 0.3) * (x - 0.3)).sum::<f64>().sqrt()
    }

    #[test]
    fn finds_the_minimum_of_a_sphere_and_never_gets_worse() {
        let b = Bounds {
            lower: vec![-1.0; 4],
            upper: vec![1.0; 4],
        };
        let s = Settings {
            seed: 11,
            ..Settings::default()
        };
        let out = run(sphere, &b, &s, &mut |_| {}).unwrap();
        assert!(out.best_fitness < 1e-3, "{}", out.best_fitness);
        assert!(out.history.windows(2).all(|w| w[1].best_rmse <= w[0].best_rmse));
        assert!(
            out.converged && out.generations < 500,
            "{} generations",
            out.generations
        );
        assert_eq!(
            out.evaluations,
            100 * (out.generations + 1),
            "every generation brings 100 new chromosomes"
        );
        // The stall criterion: no 1e-6 improvement over the last 50 generations.
        let h = &out.history;
        assert!(h[h.len() - 51].best_rmse - h[h.len() - 1].best_rmse < 1e-6);
        assert!(h[h.len() - 52].best_rmse - h[h.len() - 2].best_rmse >= 1e-6);
    }

    #[test]
    fn ftol_zero_runs_every_generation_and_a_seed_repeats() {
        let b = Bounds {
            lower: vec![-1.0; 3],
            upper: vec![1.0; 3],
        };
        let s = Settings {
            seed: 5,
            max_generations: 80,
            ftol: 0.0,
            ..Settings::default()
        };
        let a = run(sphere, &b, &s, &mut |_| {}).unwrap();
        let c = run(sphere, &b, &s, &mut |_| {}).unwrap();
        assert_eq!((a.generations, a.converged), (80, false));
        assert_eq!(a.best, c.best);
        let other = run(sphere, &b, &Settings { seed: 6, ..s }, &mut |_| {}).unwrap();
        assert_ne!(a.best, other.best);
    }

    #[test]
    fn bad_settings_are_refused() {
        let b = Bounds {
            lower: vec![0.0],
            upper: vec![0.0],
        };
        assert!(run(sphere, &b, &Settings::default(), &mut |_| {}).is_err());
    }
}
