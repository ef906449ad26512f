"""The parts of the documentation site made at build time (see ``mkdocs.yml``): the CLI
reference from the argument parsers, the API reference from the docstrings, pictures of models
drawn by ``del_core.render``, and copies of the repository files the pages link to."""
