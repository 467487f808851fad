Lorem ipsum dolor sit amet, consectetur adipiscing elit. Duis congue posuere venenatis. Class aptent taciti sociosqu ad litora torquent per conubia nostra, per inceptos himenaeos. Orci varius natoque penatibus et magnis dis parturient montes, nascetur ridiculus mus. In at efficitur sapien. Duis eleifend nunc quis elit facilisis, in ultrices felis condimentum. In scelerisque dignissim nibh, sit amet aliquet metus commodo ultrices. Aenean sed tempor urna. Mauris eu erat molestie tortor ullamcorper congue ac ut leo.
1 1.0 1.0 -1.0 -1.0
The previous line is correct
The next line has one element to few
3 1.0 1.0 -1.0

// Empty lines

Unknown line type
999 0.0 0.0 1.0 0.0