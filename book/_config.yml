# Jupyter Book 1.x configuration. Built by `python -m trailblazer build` from book/ plus the
# executed notebooks (execution is off here: papermill has already run every notebook once).
title: "Trailblazer: NASA TN D-2786, reproduced"
author: The trailblazer contributors
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, "**.ipynb_checkpoints", README.md]

execute:
  execute_notebooks: "off"

parse:
  myst_enable_extensions:
    - dollarmath
    - colon_fence
    - deflist
    - substitution

# No repository buttons: the project has no public URL yet (set repository.url and
# use_repository_button when it is published).
html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false

latex:
  latex_documents:
    targetname: trailblazer.tex

sphinx:
  # Offline: MathJax from a local copy, no widget JavaScript from a CDN; unique_scripts works
  # around Sphinx 7.4 writing one late inline script twice (a console error on every page).
  # autodoc + napoleon: the API reference pages (book/api/) from the numpydoc docstrings;
  # the build's -n makes every :func:/:mod: reference in them resolve or fail.
  extra_extensions: ["sphinx-mathjax-offline", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
  local_extensions:
    unique_scripts: _ext
    figure_captions: _ext
    page_downloads: _ext
    glue_numbers: _ext
    citation_cff: _ext
  config:
    html_context: {default_mode: light}
    nb_ipywidgets_js: {}
    html_extra_path: ["_extra"]
    intersphinx_mapping: {}
    nb_merge_streams: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
    html_show_copyright: false
    numfig: false  # the captions carry the note's own figure numbers
    html_css_files: ["trailblazer.css"]
    # API pages: signatures without type hints (the docstrings give types and units);
    # numpydoc types as text ("array_like, shape (k, m)" is prose, not a class to link);
    # "Attributes" as fields (no second description of a dataclass field). Every reference
    # to a trailblazer name must resolve; other class names in types are not checked.
    autodoc_typehints: "none"
    # defaults as written in the source (PACKAGE_DIR), never their value on the building
    # machine (a path of the checkout)
    autodoc_preserve_defaults: true
    autodoc_member_order: "bysource"
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    napoleon_use_param: false
    napoleon_use_rtype: false
    napoleon_use_ivar: true
    nitpick_ignore_regex: [["py:class", "(?!trailblazer[.]).*"]]
    # The whole theme-options mapping: jupyter-book's html: keys above do not reach the theme
    # once this mapping is given, so the download button and the footer are set here.
    html_theme_options:
      use_download_button: true
      use_fullscreen_button: true
      home_page_in_toc: true
      search_bar_text: "Search the book..."
      extra_footer: >-
        Built offline from the executed notebooks. Every figure's data is downloadable as CSV
        (the download button of each page, and the figures index); the code is BSD-3-Clause, the text and figures CC BY 4.0
        (see "How to cite, and licences").
