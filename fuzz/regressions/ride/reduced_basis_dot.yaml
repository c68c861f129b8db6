carbody: {length: 21.337, reduced_basis: .}
