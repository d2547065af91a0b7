# pre-commit install   (once, inside the activated .venv)
# The hooks run the venv's own ruff and mypy, the versions pip installed from '.[test]'.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check
        language: system
        types: [python]
        files: ^(src|tests|bench)/
      - id: mypy
        name: mypy src (strict)
        entry: mypy src
        language: system
        types: [python]
        files: ^src/
        pass_filenames: false
