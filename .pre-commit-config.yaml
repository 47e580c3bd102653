# The checks tests/run_all.sh runs first, as pre-commit hooks (pip install pre-commit; pre-commit install).
# Local hooks only, run with the tools of the checkout: cargo, and ruff from the project's venv
# (bash validation/ensure_venv.sh); nothing is fetched.
repos:
  - repo: local
    hooks:
      - id: cargo-fmt
        name: cargo fmt --check
        entry: cargo fmt --all -- --check
        language: system
        types: [rust]
        pass_filenames: false
      - id: cargo-clippy
        name: cargo clippy (warnings are errors)
        entry: cargo clippy --workspace --all-targets -- -D warnings
        language: system
        types: [rust]
        pass_filenames: false
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format --check
        entry: .venv/bin/ruff format --check
        language: system
        types: [python]
