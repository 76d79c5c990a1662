"""``python -m arsim``: the arsim command."""

from arsim.cli import main

if __name__ == "__main__":
    main()
