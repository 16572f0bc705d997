# The config layer: load_config, edits, errors with file:line:col or the field path, and
# generate() writing the CLI's bytes.
import pytest

import binsynth
from conftest import run_cli, tree_bytes, write_config


def test_load_config_is_an_editable_mapping(tmp_path):
    cfg = binsynth.load_config(write_config(tmp_path))
    assert isinstance(cfg, dict) and cfg["scenes"] == 3 and cfg["render"]["spp"] == 2
    assert cfg["camera"]["intrinsics"]["cx"] == pytest.approx(79.3)
    assert not cfg.edited
    cfg["render"]["spp"] = 4
    assert cfg.edited


def test_yaml_syntax_error_names_file_line_col(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("scenes: 2\nviews: [1, 2\n")
    with pytest.raises(binsynth.ConfigError, match=r"bad\.yaml:\d+:\d+: YAML syntax error"):
        binsynth.load_config(p)


def test_bad_value_in_file_names_file_line_col_and_field(tmp_path):
    p = write_config(tmp_path)
    p.write_text(p.read_text().replace("views: 2", "views: 0"))
    with pytest.raises(binsynth.ConfigError, match=r"tiny\.yaml:\d+:\d+: views"):
        binsynth.load_config(p)


def test_edited_value_is_named_by_its_field_path(tmp_path):
    cfg = binsynth.load_config(write_config(tmp_path))
    cfg["render"]["spp"] = -3
    with pytest.raises(binsynth.ConfigError, match=r"tiny\.yaml \(edited\): render\.spp"):
        binsynth.Generator(cfg)
    cfg["render"]["spp"] = 2
    cfg["camera"]["intrinsics"]["fx"] = float("nan")
    with pytest.raises(binsynth.ConfigError, match=r"camera\.intrinsics\.fx"):
        binsynth.Generator(cfg)
    cfg["camera"]["intrinsics"]["fx"] = 150
    cfg["bin"]["material"] = "no_such_preset"
    with pytest.raises(binsynth.ConfigError, match=r"bin\.material"):
        binsynth.Generator(cfg)


def test_values_that_are_not_config_data_are_type_errors(tmp_path):
    cfg = binsynth.load_config(write_config(tmp_path))
    cfg["render"]["spp"] = object()
    with pytest.raises(TypeError, match=r"render\.spp"):
        binsynth.Generator(cfg)
    with pytest.raises(TypeError):
        binsynth.Generator(42)
    with pytest.raises(TypeError, match="keys must be str"):
        binsynth.Generator({1: 2})


def test_generate_writes_the_cli_bytes(tmp_path, tiny):
    stats = binsynth.generate(binsynth.load_config(tiny["config"]), tmp_path / "py", seed=11, threads=2)
    assert stats["scenes"] == 3 and stats["images"] == 6 and stats["coco_written"]
    assert tree_bytes(tmp_path / "py") == tree_bytes(tiny["cli"])


def test_generate_shard_and_only_scene_match_the_cli(tmp_path, tiny):
    cfg = tiny["config"]
    binsynth.generate(str(cfg), tmp_path / "py", seed=11, shard="1/2", threads=1)
    run_cli("--seed", 11, "generate", cfg, "--out", tmp_path / "cli", "--shard", "1/2")
    assert tree_bytes(tmp_path / "py") == tree_bytes(tmp_path / "cli")
    binsynth.generate(cfg, tmp_path / "one", seed=11, only_scene=2)
    assert sorted(p.name for p in (tmp_path / "one" / "train_pbr").iterdir() if not p.name.startswith(".")) == ["000002"]
    with pytest.raises(ValueError, match="shard"):
        binsynth.generate(cfg, tmp_path / "x", shard="2/2")
    with pytest.raises(binsynth.ConfigError, match="only-scene"):
        binsynth.generate(cfg, tmp_path / "x", only_scene=9)
    assert not (tmp_path / "x").exists()


def test_an_edited_config_runs_as_edited(tmp_path):
    cfg = binsynth.load_config(write_config(tmp_path))
    cfg["views"] = 1
    cfg["scenes"] = 1
    stats = binsynth.generate(cfg, tmp_path / "out", seed=1)
    assert stats["images"] == 1
