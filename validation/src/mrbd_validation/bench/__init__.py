"""The benchmark's Python side (validation/run_benchmarks.sh): the peers of issue 7
(peers, accuracy, stepping, pythonfmu_peer), the sweep-case cost (case_cost), mrbd-fit
against pymoo (fit) and the one comparison table (table)."""
