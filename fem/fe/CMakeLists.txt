# placeholder: filled in by the owner of fem/fe
