controller: [unclosed
