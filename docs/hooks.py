"""MkDocs hook: the records' figures (results/) and the example videos (videos/) served
beside the pages, not copied into docs/."""

import os

from mkdocs.structure.files import File

#: What the pages show, by folder: the records' images (the records themselves stay in
#: the repository) and the example videos.
SHOWN = {'results': ('.png',), 'videos': ('.mp4',)}


def on_files(files, config):
  """Adds each shown file as results/... or videos/..., so pages link to it by a relative
  path."""
  root = os.path.dirname(config['config_file_path'])
  for top, endings in SHOWN.items():
    for folder, _, names in os.walk(os.path.join(root, top)):
      for name in sorted(names):
        if name.endswith(endings):
          rel = os.path.relpath(os.path.join(folder, name), root)
          files.append(File(rel, root, config['site_dir'], config['use_directory_urls']))
  return files
