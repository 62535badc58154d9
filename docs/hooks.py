"""MkDocs hook: the records' figures in results/ served beside the pages, not copied into docs/."""

import os

from mkdocs.structure.files import File

#: What the pages show from results/ (images only; the records stay in the repository).
SHOWN = ('.png',)


def on_files(files, config):
  """Adds every image under results/ as results/..., so pages link to it by a relative path."""
  root = os.path.dirname(config['config_file_path'])
  for folder, _, names in os.walk(os.path.join(root, 'results')):
    for name in sorted(names):
      if name.endswith(SHOWN):
        rel = os.path.relpath(os.path.join(folder, name), root)
        files.append(File(rel, root, config['site_dir'], config['use_directory_urls']))
  return files
