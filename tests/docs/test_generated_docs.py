import importlib.util
from pathlib import Path

GENERATOR = Path(__file__).resolve().parents[2] / "docs" / "generate.py"


def test_generated_docs_are_up_to_date():
    spec = importlib.util.spec_from_file_location("docs_generate", GENERATOR)
    generate = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generate)
    for path, text in generate.generated_files().items():
        assert path.read_text() == text, f"{path.name} is stale: run `python docs/generate.py`"
