from hexafz.cli import main

main()
