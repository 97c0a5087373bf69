# placeholder: deal.II FE tests
