"""``python -m arsim``: the arsim command."""

from arsim.cli import run

if __name__ == "__main__":
    run()
