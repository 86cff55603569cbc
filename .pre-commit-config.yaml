# The lint gate of `make lint`, before every commit: `pre-commit install` once, with .venv
# activated after `make lint` has installed the dev tools. The hooks run those pinned tools, so
# the verdict is the same as CI's.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types_or: [python, jupyter]
      - id: ruff-format
        name: ruff format --check
        entry: ruff format --check --force-exclude
        language: system
        types_or: [python, jupyter]
      - id: snakefmt
        name: snakefmt --check
        entry: snakefmt --check
        language: system
        files: ^(Snakefile|workflow/rules/.*\.smk)$
      - id: snakemake-lint
        name: snakemake --lint
        entry: snakemake --lint
        language: system
        pass_filenames: false
        files: ^(Snakefile|config\.yaml|workflow/.*)$
      - id: mypy
        name: mypy (src/armvae, pyproject.toml's [tool.mypy])
        entry: mypy
        language: system
        pass_filenames: false
        files: ^(src/armvae/.*\.py|pyproject\.toml)$
