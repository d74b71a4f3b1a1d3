from windcur.cli import main

main()
