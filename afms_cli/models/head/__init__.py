"""afms head: the head's heave and pitch under the acoustic drive (Sec 3.2)."""
