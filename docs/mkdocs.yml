# The documentation site's configuration. tools/docs.py builds the site:
# it lays the pages out under target/docs/src (hand-written pages from
# docs/site, the model cut into sections, the generated command-line
# reference, the executed notebooks), adds docs_dir, site_dir and nav to a
# copy of this file, and runs `mkdocs build --strict`.
site_name: tiresweep
site_description: Radial mobility of a car tire from the ring and plate models, on the CPU and the GPU
repo_url: https://github.com/tiresweep/tiresweep
copyright: MIT OR Apache-2.0
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
  palette:
    primary: blue grey
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: numpy
            docstring_section_style: table
            show_source: false
            show_root_heading: false
            show_root_toc_entry: false
            heading_level: 2
            # The package's own order (its `__all__`: the models first),
            # then, within a class, the source's.
            members_order: [__all__, source]
            merge_init_into_class: true
            separate_signature: true
            show_signature_annotations: true
            signature_crossrefs: false
            show_symbol_type_heading: true
            show_symbol_type_toc: true
            filters: ["!^_"]
            show_if_no_docstring: false
            inherited_members: true
            # The package's shared docstring entries (`{{key}}` lines,
            # tiresweep/_docs.py), filled as the package fills them at
            # import; the path is relative to this file's folder.
            extensions:
              - griffe_shared_docs.py:SharedDocs
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
