import sys
from pathlib import Path

# fake_boat.py sits beside the tests; make it importable without a tests package.
sys.path.insert(0, str(Path(__file__).parent))
