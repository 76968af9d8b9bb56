from facerig.cli import main

raise SystemExit(main())
