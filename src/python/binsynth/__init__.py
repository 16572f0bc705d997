"""binsynth from Python: synthetic bin-picking scenes as numpy arrays, BOP datasets, and the
depth-error scoring of pose hypotheses. docs/python.md describes both layers.

    cfg = binsynth.load_config("configs/bin_picking_30.yaml")   # a dict; edit it freely
    cfg["render"]["spp"] = 32
    g = binsynth.Generator(cfg, seed=7)
    scene = g.scene(0)                      # settles the pile (as `binsynth generate` does)
    view = scene.views[0]                   # renders on first access
    view.rgb, view.depth, view.instance_ids, view.gt
"""
import copy
import os

from ._binsynth import (ConfigError, Model, Scene, View, Views, __version__, render_depth,
                        set_log_level)
from . import _binsynth as _b

__all__ = ["Config", "ConfigError", "Generator", "Model", "Scene", "View", "Views", "load_config",
           "generate", "write_bop", "render_depth", "score_poses", "set_log_level", "__version__"]


class Config(dict):
    """A dataset config (docs/dataset.md) as Python data, validated by the CLI's parser.

    Edit it as a dict. Relative paths in it (meshes, materials/, texture folders) resolve
    against the folder of the file it was loaded from. An unedited config is read from its file,
    so errors carry file:line:col; an edited one is checked as it is now, and errors name the
    field path ("render.spp")."""

    def __init__(self, data, path):
        super().__init__(data)
        self.path = os.path.abspath(path)
        self._as_loaded = copy.deepcopy(data)

    @property
    def edited(self):
        return dict(self) != self._as_loaded

    def __repr__(self):
        return "binsynth.Config({!r}{})".format(self.path, ", edited" if self.edited else "")


def load_config(path):
    """Reads and validates a dataset config; ConfigError (a ValueError) names file:line:col."""
    path = os.fspath(path)
    cfg = Config(_b._load_yaml(path), path)
    _parsed(cfg)
    return cfg


def _parsed(config):
    if isinstance(config, _b._ParsedConfig):
        return config
    if isinstance(config, Config):
        if not config.edited:
            return _b._parse_config_file(config.path)
        return _b._parse_config_tree(dict(config), config.path + " (edited)", config.path)
    if isinstance(config, (str, os.PathLike)):
        return _b._parse_config_file(os.fspath(config))
    if isinstance(config, dict):
        base = os.path.join(os.getcwd(), "<dict>")
        return _b._parse_config_tree(config, "<dict>", base)
    raise TypeError("config: a binsynth.Config, a dict or a YAML path, got {}".format(type(config).__name__))


class Generator:
    """Scenes of a dataset config in memory: scene(k) is scene id k (first_scene + index) exactly
    as `binsynth --seed S generate CONFIG --only-scene k` makes it.

    seed: overrides the config's seed (as --seed). threads: this generator's thread budget
    (None or 0: every core); results do not depend on it."""

    def __init__(self, config, seed=None, threads=None):
        self._config = _parsed(config)
        self._g = _b._Generator(self._config, seed=seed, threads=threads)

    @property
    def scene_ids(self):
        return list(self._g.scene_ids)

    @property
    def seed(self):
        return self._g.seed

    def scene(self, k):
        if isinstance(k, bool) or not isinstance(k, int):
            raise TypeError("k: a scene id (int), got {}".format(type(k).__name__))
        return self._g.scene(k)

    def __iter__(self):
        for k in self.scene_ids:
            yield self.scene(k)

    def __len__(self):
        return len(self._g.scene_ids)


def _shard_of(shard):
    if shard is None:
        return 0, 1
    if isinstance(shard, str):
        parts = shard.split("/")
        if len(parts) == 2 and all(p.strip().isdigit() for p in parts):
            i, n = int(parts[0]), int(parts[1])
        else:
            raise ValueError("shard: 'i/N' or (i, N), got {!r}".format(shard))
    else:
        try:
            i, n = shard
        except (TypeError, ValueError):
            raise TypeError("shard: 'i/N' or (i, N), got {!r}".format(shard)) from None
    if not all(isinstance(v, int) and not isinstance(v, bool) for v in (i, n)):
        raise TypeError("shard: i and N must be ints")
    if n < 1 or not 0 <= i < n:
        raise ValueError("shard: the index must be in [0, N), got {}/{}".format(i, n))
    return i, n


def generate(config, out, seed=None, shard=None, only_scene=None, threads=None, overwrite=False):
    """Writes the dataset as `binsynth generate` does, byte for byte; returns what it did
    (scenes, images, skipped, coco_written, seconds per stage)."""
    if only_scene is not None and (isinstance(only_scene, bool) or not isinstance(only_scene, int)):
        raise TypeError("only_scene: an int scene id or None")
    i, n = _shard_of(shard)
    return _b._generate(_parsed(config), os.fspath(out), seed, i, n, only_scene, threads, bool(overwrite))


def write_bop(scene, out, overwrite=False):
    """Writes a scene of a Generator into the BOP dataset folder `out`, the same files as
    `generate --only-scene` (views not rendered yet are rendered now)."""
    if not isinstance(scene, Scene):
        raise TypeError("scene: a binsynth.Scene (Generator.scene(k)), got {}".format(type(scene).__name__))
    return _b._write_bop(scene, os.fspath(out), bool(overwrite))


def score_poses(observed_depth, predicted_mask, model, poses, K, margin_mm, threads=None):
    """The study's depth-error score of each pose hypothesis (docs/python.md):

        e_i = sum over A^i of |observed - rendered_i|,  A^i = A1 & A2 & A3
        A1: predicted_mask, A2: |observed - rendered_i| < margin_mm, A3: rendered_i > 0

    Returns a dict of arrays: e, n (|A^i|), mean (e / n, inf where n = 0), overlap (|A^i| / |A3|)
    and silhouette (|A3|). Sort by mean among poses with enough overlap: e alone favours poses
    that overlap the observation little."""
    if isinstance(margin_mm, bool) or not isinstance(margin_mm, (int, float)):
        raise TypeError("margin_mm: a number (mm)")
    return _b._score_poses(observed_depth, predicted_mask, model, poses, K, float(margin_mm), threads)
