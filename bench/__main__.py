import sys

try:
    from bench.cli import main
except KeyboardInterrupt:  # Ctrl-C while the command line itself is imported
    print("bench: interrupted (SIGINT)", file=sys.stderr)
    sys.exit(130)

sys.exit(main())
