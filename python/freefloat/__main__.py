from freefloat.cli import main

main()
