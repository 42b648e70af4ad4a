exo_add_test(contact/hunt_crossley LIBS exo_contact)
