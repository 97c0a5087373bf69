# placeholder: filled in by the owner of dem/app
