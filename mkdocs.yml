# The documentation site: `mkdocs build --strict` (or `mkdocs serve`); needs mkdocs-material (the dev extra).
# The id pages under envs/ are generated at build time by docs/hooks/env_pages.py and are not committed.
site_name: shiplanding
site_description: A quadrotor landing on a heaving vessel at a wave peak - Gymnasium environments, NMPC and PPO controllers, evaluation
docs_dir: docs
site_dir: site
use_directory_urls: true

theme:
  name: material
  font: false  # no Google fonts: the build and the pages fetch nothing from the network
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
      accent: indigo

hooks:
  - docs/hooks/env_pages.py

exclude_docs: |
  hooks/

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.superfences

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Guides:
      - The paper's world: guides/paper-world.md
      - Real seas: guides/real-seas.md
      - Sensors, wind and mismatch: guides/sensors-wind-mismatch.md
      - Evaluating controllers: guides/evaluate.md
      - Training with RL libraries: guides/rl-libraries.md
  - Environments:
      - envs/index.md  # docs/hooks/env_pages.py adds one page per registered id after this one
  - Controllers:
      - Switched NMPC: controllers/switched-nmpc.md
      - Robust NMPC: controllers/robust-nmpc.md
      - PPO agents: controllers/ppo.md
  - Benchmark:
      - The tiers and the protocol: benchmark.md
      - Leaderboard: leaderboard.md
  - Results: results.md
  - Performance: performance.md
  - Open problems: open-problems.md
  - Details:
      - Seas and spectra: seas.md
      - The hull: hull.md
      - Weather: weather.md
      - Touchdown contact: contact.md
      - Sensors, wind and mismatch in detail: sensors.md
      - Sweeps: sweep.md
      - Running on a cluster: cluster.md
      - Reproducibility: reproducibility.md
  - Architecture: architecture.md
  - Extending: extending.md
